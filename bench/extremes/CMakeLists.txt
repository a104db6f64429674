# bench/extremes: run.sh (the stability cases of issue 11 §2, driven through the real stages)
# and graintrace_tile_state, which repeats a state's periodic cell to make the large dense
# scenes of the memory and step-time measurement (run-large.sh).
add_executable(graintrace_tile_state tile_state.cpp)
target_link_libraries(graintrace_tile_state PRIVATE graintrace::stages graintrace_warnings)
