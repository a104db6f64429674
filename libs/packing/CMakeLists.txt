add_library(graintrace_packing src/size_distribution.cpp src/random_packing.cpp src/import.cpp)
add_library(graintrace::packing ALIAS graintrace_packing)
target_include_directories(graintrace_packing PUBLIC include)
target_link_libraries(graintrace_packing PUBLIC graintrace::core graintrace::io graintrace::geom PRIVATE graintrace_warnings)
