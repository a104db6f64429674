# The programs themselves, run as a user runs them: bad input gives one line, exit 2, and
# leaves existing outputs alone; good input gives valid files.
add_executable(graintrace_apps_tests test_bad_input.cpp)
target_link_libraries(graintrace_apps_tests PRIVATE graintrace::io GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_apps_tests PRIVATE GT_BIN_DIR="$<TARGET_FILE_DIR:gt-pack>")
add_dependencies(graintrace_apps_tests gt-pack gt-inspect)
gtest_discover_tests(graintrace_apps_tests DISCOVERY_TIMEOUT 60)
