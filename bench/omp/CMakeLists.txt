# What OpenMP costs on this machine, apart from graintrace: bandwidth and compute scaling from
# one thread to two, and the price of a parallel region after the other thread slept
# (bench/results/2026-12-17-thread-ranges.md). Run: graintrace_omp_probe (any OMP_WAIT_POLICY).
add_executable(graintrace_omp_probe omp_probe.cpp)
target_link_libraries(graintrace_omp_probe PRIVATE OpenMP::OpenMP_CXX graintrace_warnings)
