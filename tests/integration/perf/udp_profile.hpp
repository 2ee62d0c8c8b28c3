#pragma once
// The project's DDS profile with user data on UDP loopback only: deploy/dds/loopback.xml less
// its shared-memory transport. Fast DDS 2.9.1's SHM transport allocates on every send
// (SharedMemTransport::copy_to_shared_buffer, docs/performance.md), so the zero-allocation
// tests measure our code and Fast DDS on the UDP transport. MRAC_PERF_DDS_PROFILE overrides.
#include <cstdlib>
#include <fstream>
#include <string>

#include "process.hpp"

namespace mrac::test {

inline std::string udp_loopback_profile(const std::string& dir) {
  if (const char* forced = std::getenv("MRAC_PERF_DDS_PROFILE")) {
    return forced;
  }
  std::string text = read_file(std::string(MRAC_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  const std::string shm = "<transport_id>mrac_shm</transport_id>";
  // The first occurrence is the descriptor, the second the participant's use of it.
  if (const auto descriptor = text.find(shm); descriptor != std::string::npos) {
    if (const auto use = text.find(shm, descriptor + shm.size()); use != std::string::npos) {
      text.erase(use, shm.size());
    }
  }
  // And user data on the remaining transport (mrac.user_data_transport "shm" would refuse).
  const std::string shm_user_data = "<value>shm</value>";
  if (const auto at = text.find(shm_user_data); at != std::string::npos) {
    text.replace(at, shm_user_data.size(), "<value>all</value>");
  }
  const std::string path = dir + "/loopback_udp_only.xml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace mrac::test
