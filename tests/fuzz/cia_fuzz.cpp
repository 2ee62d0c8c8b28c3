// The long end-to-end fuzz run of the receive path (not part of ctest): 10^6 seeded CAN-ETH
// datagrams by default, each frame through every CiA decoder, a SimulatedDrive and a DriveProxy.
//   build-*/tests/cia_fuzz [datagrams] [seed]
// Exits non-zero when a promise is broken (see cia_fuzz_harness.hpp).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "cia_fuzz_harness.hpp"

int main(int argc, char** argv) {
  const std::uint64_t count = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1'000'000;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const auto start = std::chrono::steady_clock::now();
  mrac::fuzz::CiaFuzz fuzz(seed);
  const auto& t = fuzz.run(count);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::printf(
      "cia_fuzz: %llu datagrams (seed %llu) in %.2f s: %llu accepted, %llu frames, %llu decoded "
      "by a CiA decoder, %llu drive responses\n",
      static_cast<unsigned long long>(t.datagrams), static_cast<unsigned long long>(seed),
      elapsed.count(), static_cast<unsigned long long>(t.datagrams_accepted),
      static_cast<unsigned long long>(t.frames), static_cast<unsigned long long>(t.frames_decoded),
      static_cast<unsigned long long>(t.drive_tx_frames));
  if (t.broken_promises != 0) {
    std::printf("BROKEN PROMISES: %llu, first: %s\n",
                static_cast<unsigned long long>(t.broken_promises), t.first_broken_promise.c_str());
    return 1;
  }
  return 0;
}
