#pragma once
/// CAN bus budget of one control cycle on a physical classic CAN bus (docs/performance.md). Worst-case
/// frame lengths include every possible stuff bit and the 3-bit intermission.
#include <cstdint>

#include "mrac/drive/pdo.hpp"

namespace mrac::drive {

/// Worst-case bits on the wire of a classic base-format (11-bit id) data frame with `dlc`
/// bytes: 8*dlc + 47 fixed bits + floor((34 + 8*dlc - 1) / 4) stuff bits (Davis et al. 2007).
/// 55 bits for DLC 0, 135 bits for DLC 8.
constexpr std::uint32_t frame_bits_worst_case(std::uint8_t dlc) {
  const std::uint32_t data_bits = 8U * dlc;
  return data_bits + 47U + (34U + data_bits - 1U) / 4U;
}

/// The frames one control cycle puts on the bus: SYNC, the RPDOs and every TPDO.
struct CycleTraffic {
  std::uint32_t frames = 0;
  std::uint32_t bits = 0;  ///< worst case, bit-stuffed
};

/// Steady-state traffic of one cycle for `drive_count` drives (packed: at most 4). Event frames
/// (packed controlword on change, heartbeats, EMCY, SDO) are not included.
CycleTraffic cycle_traffic(Mapping mapping, std::uint32_t drive_count = 4) noexcept;

/// Worst-case bus load as a fraction (1.0 = 100 %) of `mapping` at `rate_hz` cycles per second
/// on a bus of `bitrate_bps` (infinite when bitrate_bps <= 0). The gateway warns above 0.7 and
/// refuses to start above 1.0.
double bus_load(Mapping mapping, double rate_hz, double bitrate_bps,
                std::uint32_t drive_count = 4) noexcept;

}  // namespace mrac::drive
