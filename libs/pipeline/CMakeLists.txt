# The driver's library (DESIGN.md §7): manifest parsing and validation, the stage plan with
# sweeps expanded, fingerprints, the lock file and hash cache, the process scheduler and the
# slurm executor.
add_library(graintrace_pipeline
  src/diagnostics.cpp src/manifest.cpp src/process.cpp src/plan.cpp src/files.cpp
  src/lock_file.cpp src/runner.cpp src/makefile.cpp src/stage_state.cpp src/slurm.cpp)
add_library(graintrace::pipeline ALIAS graintrace_pipeline)
target_include_directories(graintrace_pipeline PUBLIC include)
target_link_libraries(graintrace_pipeline PUBLIC graintrace::core graintrace::io PRIVATE graintrace_warnings)
