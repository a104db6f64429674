add_executable(gt-tradeoff main.cpp)
target_link_libraries(gt-tradeoff PRIVATE graintrace::report graintrace_warnings)
