# GoogleTest suite for graintrace::dem: impact against Hertz theory, periodic images, stress,
# servo control, determinism across thread counts, contact history and events, blow-up,
# bit-identical checkpoint / restart; rigid-body rotation and sphere-cluster scenes.
add_executable(graintrace_dem_tests
  test_impact.cpp test_periodicity.cpp test_stress.cpp test_servo.cpp test_determinism.cpp test_kernel.cpp
  test_checkpoint.cpp test_rigid_body.cpp test_clusters.cpp test_lean.cpp test_thread_governor.cpp)
target_link_libraries(graintrace_dem_tests PRIVATE graintrace::dem GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_dem_tests DISCOVERY_TIMEOUT 60)
