// The long fuzz run of the CAN-ETH decoder (not part of ctest): 10^6 seeded inputs by default.
//   caneth_fuzz [inputs] [seed]
// Exits non-zero when the decoder breaks a promise (see caneth_fuzz_harness.hpp).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "caneth_fuzz_harness.hpp"

int main(int argc, char** argv) {
  const std::uint64_t inputs = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1'000'000;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const auto start = std::chrono::steady_clock::now();

  const mrac::can::testing::FuzzTally tally = mrac::can::testing::run_caneth_fuzz(seed, inputs);

  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::printf("caneth_fuzz: %llu inputs (seed %llu) in %.2f s, %llu frames accepted\n",
              static_cast<unsigned long long>(tally.inputs), static_cast<unsigned long long>(seed),
              elapsed.count(), static_cast<unsigned long long>(tally.frames));
  for (std::size_t s = 0; s < tally.by_status.size(); ++s) {
    std::printf(
        "  %-40s %llu\n",
        std::string(mrac::can::to_string(static_cast<mrac::can::DatagramStatus>(s))).c_str(),
        static_cast<unsigned long long>(tally.by_status[s]));
  }
  if (tally.broken_promises != 0) {
    std::printf("BROKEN PROMISES: %llu, first: %s\n",
                static_cast<unsigned long long>(tally.broken_promises),
                tally.first_broken_promise.c_str());
    return 1;
  }
  return 0;
}
