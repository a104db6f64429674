# graintrace::geom: the periodic (deforming, triclinic) cell, particle shapes and mass properties.
add_library(graintrace_geom src/periodic_cell.cpp src/shape.cpp)
add_library(graintrace::geom ALIAS graintrace_geom)
target_include_directories(graintrace_geom PUBLIC include)
target_link_libraries(graintrace_geom PUBLIC graintrace::core PRIVATE graintrace_warnings)
