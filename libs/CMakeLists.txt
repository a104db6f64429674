# One folder per library; dependencies point one way (DESIGN.md §2):
# core <- geom <- contact <- dem; io and analysis on core and geom; pipeline on core and io.
foreach(module core io geom contact dem analysis pipeline report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
