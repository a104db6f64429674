add_executable(gt-triax main.cpp)
target_link_libraries(gt-triax PRIVATE graintrace::stages graintrace::report graintrace_warnings)
