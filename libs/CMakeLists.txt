# One folder per library; dependencies point one way (DESIGN.md §2):
# core <- geom <- contact <- dem; io and analysis on core and geom; packing (initial packings)
# on core and io; stages (what gt-compact and gt-triax share: state files, records,
# checkpoints) on dem and io; pipeline on core and io.
foreach(module core geom io packing contact dem stages analysis analysis_io pipeline report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST GRAINTRACE_EXCLUDE)
    add_subdirectory(${module})
  endif()
endforeach()
