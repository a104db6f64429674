# graintrace::analysis_io — the file side of gt-journal, gt-kinematics and gt-graph: reads
# triax files (journal in chunks, snapshots, snapshot pairs) into the in-memory algorithms of
# graintrace::analysis and writes their journal, kinematics and graph outputs.
add_library(graintrace_analysis_io
  src/triax_reader.cpp src/output.cpp
  src/journal_stage.cpp src/kinematics_stage.cpp src/graph_stage.cpp)
add_library(graintrace::analysis_io ALIAS graintrace_analysis_io)
target_include_directories(graintrace_analysis_io PUBLIC include)
target_link_libraries(graintrace_analysis_io
  PUBLIC graintrace::analysis graintrace::io
  PRIVATE graintrace_warnings)
