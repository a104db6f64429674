# Google Benchmark of the simulation kernel: particle-steps per second for a jammed packing of
# 6400 spheres (Hertz-Mindlin, paper material) on 1 and 2 threads. The packing is made in the
# benchmark (isotropic servo to 100 kPa) and cached in the build folder.
add_executable(graintrace_engine_bench bench_engine.cpp)
target_link_libraries(graintrace_engine_bench PRIVATE graintrace::dem benchmark::benchmark graintrace_warnings)
target_compile_definitions(graintrace_engine_bench PRIVATE
  GRAINTRACE_BENCH_CACHE="${CMAKE_CURRENT_BINARY_DIR}/jammed_6400.bin")
