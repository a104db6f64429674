# Benchmarks (Google Benchmark and whole-program comparisons); never run by ctest.
file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS bench_dirs)
  get_filename_component(dir_name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir_name IN_LIST GRAINTRACE_EXCLUDE)
    add_subdirectory(${dir})
  endif()
endforeach()
