#include "mrac/drive/bus_load.hpp"

#include <algorithm>
#include <limits>

namespace mrac::drive {

CycleTraffic cycle_traffic(Mapping mapping, std::uint32_t drive_count) noexcept {
  CycleTraffic traffic{1, frame_bits_worst_case(0)};  // SYNC
  auto add = [&traffic](std::uint32_t count, std::uint8_t dlc) {
    traffic.frames += count;
    traffic.bits += count * frame_bits_worst_case(dlc);
  };
  switch (mapping) {
    case Mapping::kDefault:
      add(drive_count, 4);  // RPDO1
      add(drive_count, 8);  // TPDO1
      add(drive_count, 6);  // TPDO2
      break;
    case Mapping::kPacked:
      add(1, 8);                                                        // shared RPDO
      add(std::min<std::uint32_t>(drive_count, kPackedDriveCount), 8);  // TPDO1
      break;
  }
  return traffic;
}

double bus_load(Mapping mapping, double rate_hz, double bitrate_bps,
                std::uint32_t drive_count) noexcept {
  if (!(bitrate_bps > 0.0)) {
    return std::numeric_limits<double>::infinity();  // no bus can carry it
  }
  return static_cast<double>(cycle_traffic(mapping, drive_count).bits) * rate_hz / bitrate_bps;
}

}  // namespace mrac::drive
