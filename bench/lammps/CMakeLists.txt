# The graintrace half of the LAMMPS side-by-side benchmark (run.sh drives both halves). It shares
# the engine benchmark's cached jammed packing.
add_executable(graintrace_lammps_side lammps_side.cpp)
target_link_libraries(graintrace_lammps_side PRIVATE graintrace::dem graintrace::stages graintrace_warnings)
target_compile_definitions(graintrace_lammps_side PRIVATE
  GRAINTRACE_BENCH_CACHE="${CMAKE_BINARY_DIR}/bench/engine/jammed_6400.bin")
