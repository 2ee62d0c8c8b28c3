// libFuzzer entry point for the CAN-ETH decoder. The project builds with g++ (clang 14 cannot
// compile its std::expected), so this target is built by hand from the repository root:
//   clang++ -std=c++2b -O1 -g -fsanitize=fuzzer,address,undefined -Ilibs/can/include \
//     -Ilibs/common/include tests/unit/can/caneth_fuzz_target.cpp libs/can/src/caneth_codec.cpp \
//     -o /tmp/caneth_libfuzzer && /tmp/caneth_libfuzzer -runs=1000000
// Aborts when the decoder breaks a promise (see caneth_fuzz_harness.hpp).
#include <cstdlib>

#include "caneth_fuzz_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mrac::can::testing::FuzzTally tally;
  mrac::can::testing::check_datagram(std::span<const std::uint8_t>(data, size), tally);
  if (tally.broken_promises != 0) {
    std::abort();
  }
  return 0;
}
