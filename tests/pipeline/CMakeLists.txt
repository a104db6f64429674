# End-to-end tests of gt-run: the real driver runs gt-fake-stage (a tiny stage program built
# for these tests only, into the same bin/) on throw-away manifests in temporary folders.
add_executable(gt-fake-stage fake_stage.cpp)
target_link_libraries(gt-fake-stage PRIVATE graintrace::io graintrace_warnings)

add_executable(graintrace_pipeline_tests manifest_errors_test.cpp run_test.cpp make_test.cpp driver_harness.cpp)
target_link_libraries(graintrace_pipeline_tests PRIVATE graintrace::pipeline GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_pipeline_tests PRIVATE GT_BIN_DIR="$<TARGET_FILE_DIR:gt-run>")
add_dependencies(graintrace_pipeline_tests gt-run gt-fake-stage)
gtest_discover_tests(graintrace_pipeline_tests TEST_PREFIX "pipeline." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 60)

# The emitted Makefile with the real stages on a tiny scene (h5diff from hdf5-tools), and the
# manifests in pipelines/ checked by the driver against the real programs.
add_executable(graintrace_pipeline_make_tests make_stages_test.cpp driver_harness.cpp)
target_link_libraries(graintrace_pipeline_make_tests PRIVATE GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_pipeline_make_tests PRIVATE GT_BIN_DIR="$<TARGET_FILE_DIR:gt-run>"
                           GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(graintrace_pipeline_make_tests gt-run gt-pack gt-compact gt-triax gt-xdmf gt-journal gt-kinematics
                 gt-graph gt-report gt-compare gt-lammps)
gtest_discover_tests(graintrace_pipeline_make_tests TEST_PREFIX "pipeline." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 300)

# gt-run --executor slurm against a single-node SLURM the tests start and stop themselves
# (slurm/start-slurm.sh, slurm/stop-slurm.sh; Debian slurm-wlm and munge, installed by
# scripts/setup-extras.sh). Each test skips, saying why, where SLURM cannot be started,
# unless GT_REQUIRE_SLURM=1 (CI), where that fails it. One at a time (RESOURCE_LOCK): each starts
# a cluster of its own.
set(GT_SLURM_TEST_DEFINITIONS GT_BIN_DIR="$<TARGET_FILE_DIR:gt-run>"
    GT_SLURM_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}/slurm" GT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(graintrace_pipeline_slurm_tests slurm_test.cpp slurm_cluster.cpp driver_harness.cpp)
target_link_libraries(graintrace_pipeline_slurm_tests PRIVATE graintrace::pipeline GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_pipeline_slurm_tests PRIVATE ${GT_SLURM_TEST_DEFINITIONS})
add_dependencies(graintrace_pipeline_slurm_tests gt-run gt-fake-stage)
gtest_discover_tests(graintrace_pipeline_slurm_tests TEST_PREFIX "pipeline." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 180 RESOURCE_LOCK slurm)

# The same with the real stages: the quickstart manifest and a 4-branch sweep, compared with
# the local executor (h5diff from hdf5-tools).
add_executable(graintrace_pipeline_slurm_stages_tests slurm_stages_test.cpp slurm_cluster.cpp driver_harness.cpp)
target_link_libraries(graintrace_pipeline_slurm_stages_tests PRIVATE GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_pipeline_slurm_stages_tests PRIVATE ${GT_SLURM_TEST_DEFINITIONS})
add_dependencies(graintrace_pipeline_slurm_stages_tests gt-run gt-pack gt-compact gt-triax gt-xdmf gt-journal
                 gt-kinematics gt-graph gt-report)
gtest_discover_tests(graintrace_pipeline_slurm_stages_tests TEST_PREFIX "pipeline." DISCOVERY_TIMEOUT 30
                     PROPERTIES TIMEOUT 1200 RESOURCE_LOCK slurm)
