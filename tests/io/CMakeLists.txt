# libs/core and libs/io: parameters, hashing, HDF5 round trips, schema checks, atomic outputs.
add_executable(graintrace_io_tests test_params.cpp test_h5.cpp test_schema.cpp)
target_link_libraries(graintrace_io_tests PRIVATE graintrace::io GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_io_tests DISCOVERY_TIMEOUT 60)
