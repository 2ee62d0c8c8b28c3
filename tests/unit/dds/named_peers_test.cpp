// The alive participants of one name, as discovery reports them.
#include "mrac/dds/named_peers.hpp"

#include <gtest/gtest.h>

#include <array>

namespace mrac::dds {
namespace {

std::uint64_t key_of(std::uint8_t last) {
  std::array<std::uint8_t, 12> prefix{0x01, 0x0F, 0x12, 0x34};
  prefix[11] = last;
  return participant_key(prefix.data());
}

TEST(NamedPeers, TracksWhoIsAliveAndCountsThem) {
  NamedPeers peers("mrac-supervisor");
  EXPECT_FALSE(peers.contains(key_of(1)));
  peers.update(key_of(1), true);
  peers.update(key_of(1), true);  // a QoS change is not a second participant
  EXPECT_TRUE(peers.contains(key_of(1)));
  EXPECT_EQ(peers.alive(), 1);
  peers.update(key_of(2), true);
  EXPECT_EQ(peers.alive(), 2);
  peers.update(key_of(1), false);
  EXPECT_FALSE(peers.contains(key_of(1)));
  EXPECT_TRUE(peers.contains(key_of(2)));
  EXPECT_EQ(peers.alive(), 1);
}

TEST(NamedPeers, OneBeyondTheSlotsIsStillCounted) {
  NamedPeers peers("mrac-joint-1");
  for (std::uint8_t i = 1; i <= NamedPeers::kSlots + 1; ++i) {
    peers.update(key_of(i), true);
  }
  EXPECT_EQ(peers.alive(), static_cast<int>(NamedPeers::kSlots) + 1);
}

TEST(NamedPeers, KeysDifferByPrefixAndAreNeverZero) {
  EXPECT_NE(key_of(1), key_of(2));
  EXPECT_NE(key_of(0), 0U);
}

}  // namespace
}  // namespace mrac::dds
