# graintrace::dem: the simulation kernel (neighbour search, force loop, integrator), cell
# servo controllers, diagnostics and contact events.
add_library(graintrace_dem
  src/particles.cpp src/system.cpp src/neighbour.cpp src/simulation.cpp src/diagnostics.cpp
  src/servo.cpp src/packing.cpp src/checkpoint.cpp)
add_library(graintrace::dem ALIAS graintrace_dem)
target_include_directories(graintrace_dem PUBLIC include)
target_link_libraries(graintrace_dem PUBLIC graintrace::contact PRIVATE graintrace_warnings)
