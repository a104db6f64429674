# Cost of a cluster-step against a sphere-step on the same number of particles (same sizes,
# same contact model and material, both squeezed from a loose gas to a contact network by the
# same isotropic servo schedule), one thread. Prints wall and CPU time per particle-step and the
# kernel's timing split. Never run by ctest.
add_executable(graintrace_cluster_bench bench_clusters.cpp)
target_link_libraries(graintrace_cluster_bench PRIVATE graintrace::dem graintrace_warnings)
