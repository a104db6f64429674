# gt-run: the Make-style pipeline driver (DESIGN.md §7, docs/manifest.md).
add_executable(gt-run main.cpp)
target_link_libraries(gt-run PRIVATE graintrace::pipeline graintrace_warnings)
