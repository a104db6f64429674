add_executable(gt-compare main.cpp)
target_link_libraries(gt-compare PRIVATE graintrace::report graintrace_warnings)
