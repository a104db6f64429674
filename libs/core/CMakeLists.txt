add_library(graintrace_core
  src/error.cpp src/sha256.cpp src/log.cpp src/params.cpp src/app.cpp src/rng.cpp
  ${GRAINTRACE_VERSION_CPP})
add_dependencies(graintrace_core graintrace_version_stamp)
add_library(graintrace::core ALIAS graintrace_core)
target_include_directories(graintrace_core PUBLIC include)
target_link_libraries(graintrace_core
  PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog CLI11::CLI11 OpenMP::OpenMP_CXX
  PRIVATE OpenSSL::Crypto graintrace_warnings)
