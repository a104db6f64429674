add_executable(gt-xdmf main.cpp)
target_link_libraries(gt-xdmf PRIVATE graintrace::report graintrace_warnings)
