# One thin program per stage: parse the command line, call a library, map errors to exit codes.
file(GLOB app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/gt-*)
foreach(dir IN LISTS app_dirs)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
