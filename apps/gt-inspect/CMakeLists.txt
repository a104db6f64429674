add_executable(gt-inspect main.cpp)
target_link_libraries(gt-inspect PRIVATE graintrace::packing graintrace_warnings)
