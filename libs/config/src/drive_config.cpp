#include "mrac/config/drive_config.hpp"

#include <string>

namespace mrac::config {
namespace {

constexpr std::int64_t kMaxU16 = 65535;
constexpr std::int64_t kMaxTimeout_ms = 60'000;

// Reads an optional integer key into `out` (keeping its default when absent).
template <class Int>
Result<void> read_integer(const ConfigNode& node, std::string_view key, Int& out, std::int64_t min,
                          std::int64_t max) {
  auto value = node.integer_or(key, static_cast<std::int64_t>(out), min, max);
  if (!value) {
    return std::unexpected(value.error());
  }
  out = static_cast<Int>(*value);
  return {};
}

Result<void> read_number(const ConfigNode& node, std::string_view key, double& out, double min,
                         double max) {
  auto value = node.number_or(key, out, min, max);
  if (!value) {
    return std::unexpected(value.error());
  }
  out = *value;
  return {};
}

Result<drive::DriveParams> load_drives(const ConfigNode& node) {
  if (auto ok = node.allow_only({"heartbeat_producer_ms", "master_heartbeat_producer_ms",
                                 "master_heartbeat_consumer_ms", "drive_heartbeat_timeout_ms",
                                 "abort_connection_option", "quick_stop_option",
                                 "quick_stop_ramp_v_per_s", "slow_down_ramp_v_per_s",
                                 "over_current_time_ms", "sync_timeout_ms", "sdo_timeout_ms"});
      !ok) {
    return std::unexpected(ok.error());
  }
  drive::DriveParams p;
  auto abort_option = static_cast<std::int16_t>(p.abort_connection_option);
  auto quick_stop_option = static_cast<std::int16_t>(p.quick_stop_option);
  Result<void> steps[] = {
      read_integer(node, "heartbeat_producer_ms", p.heartbeat_producer_ms, 1, kMaxU16),
      read_integer(node, "master_heartbeat_producer_ms", p.master_heartbeat_producer_ms, 1,
                   kMaxU16),
      read_integer(node, "master_heartbeat_consumer_ms", p.master_heartbeat_consumer_ms, 1,
                   kMaxU16),
      read_integer(node, "drive_heartbeat_timeout_ms", p.drive_heartbeat_timeout_ms, 1, kMaxU16),
      read_integer(node, "abort_connection_option", abort_option, 0, 3),
      read_integer(node, "quick_stop_option", quick_stop_option, 0, 6),
      read_number(node, "quick_stop_ramp_v_per_s", p.quick_stop_ramp_v_per_s, 0.001, 1e6),
      read_number(node, "slow_down_ramp_v_per_s", p.slow_down_ramp_v_per_s, 0.001, 1e6),
      read_integer(node, "over_current_time_ms", p.over_current_time_ms, 0, kMaxTimeout_ms),
      read_integer(node, "sync_timeout_ms", p.sync_timeout_ms, 1, kMaxTimeout_ms),
      read_integer(node, "sdo_timeout_ms", p.sdo_timeout_ms, 1, kMaxTimeout_ms),
  };
  for (const auto& step : steps) {
    if (!step) {
      return std::unexpected(step.error());
    }
  }
  p.abort_connection_option = *drive::abort_connection_option_from(abort_option);
  const auto quick_stop = drive::quick_stop_option_from(quick_stop_option);
  if (!quick_stop) {
    return std::unexpected(node.error_at(
        "quick_stop_option",
        std::to_string(quick_stop_option) + " is not supported: one of 0, 1, 2, 5, 6"));
  }
  p.quick_stop_option = *quick_stop;
  if (p.master_heartbeat_consumer_ms <= p.master_heartbeat_producer_ms) {
    return std::unexpected(node.error_at("master_heartbeat_consumer_ms",
                                         std::to_string(p.master_heartbeat_consumer_ms) +
                                             " must exceed master_heartbeat_producer_ms (" +
                                             std::to_string(p.master_heartbeat_producer_ms) + ")"));
  }
  if (p.drive_heartbeat_timeout_ms <= p.heartbeat_producer_ms) {
    return std::unexpected(node.error_at("drive_heartbeat_timeout_ms",
                                         std::to_string(p.drive_heartbeat_timeout_ms) +
                                             " must exceed heartbeat_producer_ms (" +
                                             std::to_string(p.heartbeat_producer_ms) + ")"));
  }
  return p;
}

Result<drive::BusParams> load_bus(const ConfigNode& node) {
  if (auto ok = node.allow_only({"uri", "mapping", "bitrate_bps"}); !ok) {
    return std::unexpected(ok.error());
  }
  drive::BusParams bus;
  auto uri = node.string_or("uri", bus.uri);
  if (!uri) {
    return std::unexpected(uri.error());
  }
  if (!uri->starts_with("caneth:") && !uri->starts_with("socketcan:")) {
    return std::unexpected(node.error_at(
        "uri", "'" + *uri + "' is not caneth:<port>@<host>:<port> or socketcan:<ifname>"));
  }
  bus.uri = *uri;
  if (node.has("mapping")) {
    auto mapping = node.choice("mapping", {"default", "packed"});
    if (!mapping) {
      return std::unexpected(mapping.error());
    }
    bus.mapping = *mapping == "packed" ? drive::Mapping::kPacked : drive::Mapping::kDefault;
  }
  if (node.has("bitrate_bps")) {
    auto bitrate = node.number("bitrate_bps", 10'000.0, 1'000'000.0);
    if (!bitrate) {
      return std::unexpected(bitrate.error());
    }
    bus.bitrate_bps = *bitrate;
  }
  return bus;
}

}  // namespace

Result<DriveConfig> load_drive_config(const ConfigNode& root) {
  DriveConfig config;
  if (root.has("drives")) {
    auto section = root.child("drives");
    if (!section) {
      return std::unexpected(section.error());
    }
    auto drives = load_drives(*section);
    if (!drives) {
      return std::unexpected(drives.error());
    }
    config.drives = *drives;
  }
  if (root.has("bus")) {
    auto section = root.child("bus");
    if (!section) {
      return std::unexpected(section.error());
    }
    auto bus = load_bus(*section);
    if (!bus) {
      return std::unexpected(bus.error());
    }
    config.bus = *bus;
  }
  return config;
}

}  // namespace mrac::config
