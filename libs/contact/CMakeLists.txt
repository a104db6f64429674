# graintrace::contact: contact models, their per-contact state and the model registry table.
add_library(graintrace_contact src/registry.cpp)
add_library(graintrace::contact ALIAS graintrace_contact)
target_include_directories(graintrace_contact PUBLIC include)
target_link_libraries(graintrace_contact PUBLIC graintrace::geom graintrace::core PRIVATE graintrace_warnings)
