# graintrace::analysis — in-memory algorithms behind gt-journal, gt-kinematics and gt-graph:
# contact journal statistics, contact kinematics, graph distances and force chains, and the
# small statistics toolkit they share. Reads data handed to it, never simulates, no HDF5.
add_library(graintrace_analysis
  src/statistics.cpp src/journal.cpp src/kinematics.cpp src/graph.cpp)
add_library(graintrace::analysis ALIAS graintrace_analysis)
target_include_directories(graintrace_analysis PUBLIC include)
target_link_libraries(graintrace_analysis
  PUBLIC graintrace::core
  PRIVATE graintrace_warnings)
