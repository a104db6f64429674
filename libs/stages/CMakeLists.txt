# graintrace::stages: what the simulation programs share on top of the kernel: state files
# to and from a System, the loading records (series, journal, snapshots), checkpoints, progress.
add_library(graintrace_stages src/state_io.cpp src/stage_params.cpp src/run_loop.cpp src/triax_records.cpp src/checkpoint_io.cpp src/tracks.cpp)
add_library(graintrace::stages ALIAS graintrace_stages)
target_include_directories(graintrace_stages PUBLIC include)
target_link_libraries(graintrace_stages PUBLIC graintrace::dem graintrace::io PRIVATE graintrace_warnings)
