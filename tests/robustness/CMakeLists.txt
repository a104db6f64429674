# Robustness of the programs as a hostile user meets them (issue 13): a full disk, damaged
# files (a corruption / fault-injection corpus made here), outputs over devices or inputs, bad
# parameters in --check, stale temporaries. Each case runs the real programs in its own folder.
add_executable(graintrace_robustness_tests test_robustness.cpp test_corruption_corpus.cpp)
target_link_libraries(graintrace_robustness_tests PRIVATE graintrace::io GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_robustness_tests PRIVATE GT_BIN_DIR="$<TARGET_FILE_DIR:gt-pack>")
add_dependencies(graintrace_robustness_tests gt-pack gt-inspect gt-compact gt-triax gt-journal)
gtest_discover_tests(graintrace_robustness_tests TEST_PREFIX "robustness." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60)
