# Version string from `git describe` at build time (not configure time), written to a
# generated source only when it changes so unchanged builds stay unchanged.
set(GRAINTRACE_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(graintrace_version_stamp
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${GRAINTRACE_VERSION_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${GRAINTRACE_VERSION_CPP}
  COMMENT "graintrace version from git describe")
