include(${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake)
add_library(graintrace_io src/h5.cpp src/atomic.cpp src/schema.cpp src/provenance.cpp src/particles.cpp src/shapes.cpp src/row_reader.cpp
  ${GRAINTRACE_SCHEMAS_CPP})
add_library(graintrace::io ALIAS graintrace_io)
target_include_directories(graintrace_io PUBLIC include ${HDF5_INCLUDE_DIRS})
target_link_libraries(graintrace_io PUBLIC graintrace::core graintrace::geom ${HDF5_C_LIBRARIES} PRIVATE graintrace_warnings)
target_compile_definitions(graintrace_io PUBLIC ${HDF5_DEFINITIONS})
