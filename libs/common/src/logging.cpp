#include "mrac/common/logging.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <vector>

namespace mrac {

Result<void> setup_logging(const std::string& process_name, const std::string& log_file,
                           const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    return fail("log level '" + level + "' is not one of trace, debug, info, warn, error, off");
  }
  std::vector<spdlog::sink_ptr> sinks;
  sinks.push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  if (!log_file.empty()) {
    try {
      const auto parent = std::filesystem::path(log_file).parent_path();
      if (!parent.empty()) {
        std::filesystem::create_directories(parent);
      }
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, true));
    } catch (const std::exception& e) {
      return fail("cannot open log file '" + log_file + "': " + e.what());
    }
  }
  auto logger = std::make_shared<spdlog::logger>(process_name, sinks.begin(), sinks.end());
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::info);
  // Local time with its UTC offset, so that logs of several hosts line up.
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e%z [%n] %^%l%$ %v");
  spdlog::set_default_logger(logger);
  spdlog::info("pid {}{}", static_cast<long>(::getpid()),
               log_file.empty() ? std::string() : ", logging to " + log_file);
  return {};
}

}  // namespace mrac
