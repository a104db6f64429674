add_executable(gt-pack main.cpp)
target_link_libraries(gt-pack PRIVATE graintrace::packing graintrace_warnings)
