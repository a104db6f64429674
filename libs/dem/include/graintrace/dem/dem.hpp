// Convenience header for graintrace::dem: System, Simulation, servos, diagnostics, events,
// checkpoints.
#pragma once
#include <graintrace/dem/checkpoint.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/events.hpp>
#include <graintrace/dem/packing.hpp>
#include <graintrace/dem/servo.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/dem/system.hpp>
