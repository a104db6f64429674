# GoogleTest suite for graintrace::contact: force laws against closed forms (Hertz, Mindlin,
# Coulomb), dissipation, objectivity, the registry table and the 2-lane hertz_mindlin routine.
add_executable(graintrace_contact_tests test_hertz_mindlin.cpp test_objectivity.cpp test_registry.cpp
  test_hertz_mindlin_x2.cpp)
target_link_libraries(graintrace_contact_tests PRIVATE graintrace::contact GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_contact_tests DISCOVERY_TIMEOUT 60)
