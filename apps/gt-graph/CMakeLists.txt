add_executable(gt-graph main.cpp)
target_link_libraries(gt-graph PRIVATE graintrace::analysis_io graintrace_warnings)
