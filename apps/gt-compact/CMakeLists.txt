add_executable(gt-compact main.cpp)
target_link_libraries(gt-compact PRIVATE graintrace::stages graintrace_warnings)
