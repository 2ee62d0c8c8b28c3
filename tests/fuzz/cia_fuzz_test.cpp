// The short end-to-end fuzz run in ctest: 10^5 seeded datagrams (cia_fuzz runs 10^6+).
#include <gtest/gtest.h>

#include "cia_fuzz_harness.hpp"

namespace mrac::fuzz {
namespace {

TEST(CiaFuzz, HundredThousandMutatedDatagramsBreakNoPromiseOfTheReceivePath) {
  CiaFuzz fuzz(20261213);
  const CiaFuzzTally& t = fuzz.run(100'000);
  EXPECT_EQ(t.broken_promises, 0u) << t.first_broken_promise;
  EXPECT_EQ(t.datagrams, 100'000u);
  EXPECT_GT(t.datagrams_accepted, 40'000u);  // the mutations leave most datagrams decodable
  EXPECT_GT(t.frames_decoded, 10'000u);      // and reach the CiA decoders' accepting paths
  EXPECT_GT(t.drive_tx_frames, 1'000u);      // and the drive answers
}

}  // namespace
}  // namespace mrac::fuzz
