add_executable(gt-journal main.cpp)
target_link_libraries(gt-journal PRIVATE graintrace::analysis_io graintrace_warnings)
