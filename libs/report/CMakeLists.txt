# graintrace::report — what gt-report and gt-xdmf share: the paper's reference values (one
# typed-in table), the quasi-static diagnostics of a loading series, report documents rendered
# as HTML and Markdown, gnuplot figures, atomic report folders, and the ParaView XDMF sidecar.
add_library(graintrace_report
  src/paper_reference.cpp src/document.cpp src/figure.cpp src/staged_folder.cpp src/loading.cpp
  src/report.cpp src/measures.cpp src/tradeoff.cpp src/xdmf.cpp)
add_library(graintrace::report ALIAS graintrace_report)
target_include_directories(graintrace_report PUBLIC include)
target_link_libraries(graintrace_report
  PUBLIC graintrace::analysis_io graintrace::io
  PRIVATE graintrace_warnings)
