#include "graintrace/core/log.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "graintrace/core/error.hpp"

namespace graintrace {

void setup_logging(const std::string& program, const std::string& level, const std::string& log_file) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off")
    throw bad_input("--log-level " + level + ": expected trace, debug, info, warn, error or off");
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  sinks.back()->set_pattern("%^" + program + " %l:%$ %v");
  if (!log_file.empty()) {
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, false));
    } catch (const spdlog::spdlog_ex& e) {
      throw bad_input("--log-file " + log_file + ": cannot be opened: " + e.what());
    }
    sinks.back()->set_pattern("%Y-%m-%dT%H:%M:%S.%e " + program + " %l: %v");
  }
  auto logger = std::make_shared<spdlog::logger>(program, sinks.begin(), sinks.end());
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

}  // namespace graintrace
