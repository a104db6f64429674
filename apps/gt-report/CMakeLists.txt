add_executable(gt-report main.cpp)
target_link_libraries(gt-report PRIVATE graintrace::report graintrace_warnings)
