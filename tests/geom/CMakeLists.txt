# GoogleTest suite for graintrace::geom: periodic cell algebra and sphere mass properties.
add_executable(graintrace_geom_tests test_periodic_cell.cpp test_shape.cpp)
target_link_libraries(graintrace_geom_tests PRIVATE graintrace::geom GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_geom_tests DISCOVERY_TIMEOUT 60)
