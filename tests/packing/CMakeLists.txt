# libs/packing: size distribution, random placement, CSV and LAMMPS import/export.
add_executable(graintrace_packing_tests test_size_distribution.cpp test_random_packing.cpp test_import.cpp)
target_link_libraries(graintrace_packing_tests PRIVATE graintrace::packing GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_packing_tests DISCOVERY_TIMEOUT 60)
