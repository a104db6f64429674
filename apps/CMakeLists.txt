# One thin program per stage: parse the command line, call a library, map errors to exit codes.
file(GLOB app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/gt-*)
foreach(dir IN LISTS app_dirs)
  get_filename_component(dir_name ${dir} NAME)
  if(EXISTS ${dir}/CMakeLists.txt AND NOT dir_name IN_LIST GRAINTRACE_EXCLUDE)
    add_subdirectory(${dir})
  endif()
endforeach()
