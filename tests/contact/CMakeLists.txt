# GoogleTest suite for graintrace::contact: force laws against closed forms (Hertz, Mindlin,
# Coulomb, Cattaneo-Mindlin and Mindlin-Deresiewicz for jager), dissipation, objectivity, the
# registry table and the bit-identity of every number width.
add_executable(graintrace_contact_tests test_hertz_mindlin.cpp test_jager.cpp test_objectivity.cpp test_registry.cpp
  test_lanes.cpp)
target_link_libraries(graintrace_contact_tests PRIVATE graintrace::contact GTest::gtest_main graintrace_warnings)
gtest_discover_tests(graintrace_contact_tests DISCOVERY_TIMEOUT 60)
