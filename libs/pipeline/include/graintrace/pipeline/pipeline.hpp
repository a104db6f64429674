// Convenience header for the driver library: manifest -> plan -> run (DESIGN.md §7).
#pragma once
#include "graintrace/pipeline/diagnostics.hpp"
#include "graintrace/pipeline/files.hpp"
#include "graintrace/pipeline/lock_file.hpp"
#include "graintrace/pipeline/makefile.hpp"
#include "graintrace/pipeline/manifest.hpp"
#include "graintrace/pipeline/plan.hpp"
#include "graintrace/pipeline/process.hpp"
#include "graintrace/pipeline/runner.hpp"
#include "graintrace/pipeline/slurm.hpp"
#include "graintrace/pipeline/stage_state.hpp"
