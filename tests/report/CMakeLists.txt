# libs/report, gt-report, gt-compare and gt-xdmf on synthetic inputs: the quasi-static measures and the
# friction angle against hand-worked values, report content, missing inputs, figures, and
# the XDMF parsed back with every referenced dataset checked. Reuses the triax fixture of
# tests/analysis_io (read-only).
add_executable(graintrace_report_tests
  ${CMAKE_SOURCE_DIR}/tests/analysis_io/triax_fixture.cpp report_fixture.cpp
  test_units.cpp test_report.cpp test_compare.cpp test_tradeoff.cpp test_xdmf.cpp)
target_include_directories(graintrace_report_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/analysis_io)
target_link_libraries(graintrace_report_tests
  PRIVATE graintrace::report GTest::gtest_main graintrace_warnings)
target_compile_definitions(graintrace_report_tests PRIVATE GT_BIN_DIR="$<TARGET_FILE_DIR:gt-report>")
add_dependencies(graintrace_report_tests gt-report gt-compare gt-tradeoff gt-xdmf)
if(TARGET gt-journal)  # the end-to-end case with a real gt-journal output
  add_dependencies(graintrace_report_tests gt-journal)
  target_compile_definitions(graintrace_report_tests PRIVATE GT_HAVE_GT_JOURNAL=1)
endif()
if(TARGET gt-pack AND TARGET gt-compact AND TARGET gt-triax)  # the tiny quickstart chain opened in ParaView
  add_dependencies(graintrace_report_tests gt-pack gt-compact gt-triax)
  target_compile_definitions(graintrace_report_tests PRIVATE GT_HAVE_SIMULATION_STAGES=1)
endif()
# The ParaView cases (pvpython, xvfb-run, and for one a small simulation) get more time.
gtest_discover_tests(graintrace_report_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-GtXdmfParaView.*" PROPERTIES TIMEOUT 60)
# The ParaView cases start an Xvfb each: one at a time (two side by side under ctest -j2 met
# each other's display, "bad X server connection", and failed).
gtest_discover_tests(graintrace_report_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "GtXdmfParaView.*"
                     PROPERTIES TIMEOUT 600 RESOURCE_LOCK x_display)
