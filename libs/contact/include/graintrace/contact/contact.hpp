// Convenience header for graintrace::contact: materials, kinematics, the models and their registry.
#pragma once
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/contact/material.hpp>
#include <graintrace/contact/registry.hpp>
