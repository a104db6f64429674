add_executable(gt-lammps main.cpp lammps_files.cpp)
target_link_libraries(gt-lammps PRIVATE graintrace::stages graintrace::report graintrace_warnings)
