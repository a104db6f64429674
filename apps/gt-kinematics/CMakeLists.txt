add_executable(gt-kinematics main.cpp)
target_link_libraries(gt-kinematics PRIVATE graintrace::analysis_io graintrace_warnings)
