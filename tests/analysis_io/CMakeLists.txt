# libs/analysis_io and the programs gt-journal, gt-kinematics, gt-graph, run on crafted triax
# files (triax_fixture): known lifetimes, chunked = whole reads, a pure rolling step, an affine
# lattice, bad inputs, and every output validated against its schema.
add_executable(graintrace_analysis_io_tests
  triax_fixture.cpp test_journal.cpp test_kinematics.cpp test_graph.cpp test_bad_input.cpp)
target_link_libraries(graintrace_analysis_io_tests
  PRIVATE graintrace::analysis_io GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_analysis_io_tests PRIVATE GT_BIN_DIR="$<TARGET_FILE_DIR:gt-journal>")
add_dependencies(graintrace_analysis_io_tests gt-journal gt-kinematics gt-graph gt-pack)
gtest_discover_tests(graintrace_analysis_io_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
