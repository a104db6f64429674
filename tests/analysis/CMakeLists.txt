# GoogleTest suite for graintrace::analysis: closed-form and hand-computed cases for the
# journal, kinematics, graph and statistics algorithms.
add_executable(graintrace_analysis_tests
  test_statistics.cpp test_journal.cpp test_kinematics.cpp test_graph.cpp)
target_link_libraries(graintrace_analysis_tests
  PRIVATE graintrace::analysis GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_analysis_tests DISCOVERY_TIMEOUT 60)
