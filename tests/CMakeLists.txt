# One GoogleTest binary per library; tests/pipeline holds end-to-end tests on tiny scenes.
# tests/support: headers every test binary shares (per-test scratch folders).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  get_filename_component(dir_name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir_name IN_LIST GRAINTRACE_EXCLUDE)
    add_subdirectory(${dir})
  endif()
endforeach()
