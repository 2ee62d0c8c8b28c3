#include "mrac/can/socketcan_bus.hpp"

#include <gtest/gtest.h>
#include <net/if.h>

#include <chrono>
#include <string>

#include "mrac/can/can_bus.hpp"
#include "scripted_bus.hpp"

namespace mrac::can {
namespace {

using std::chrono::milliseconds;
using testing::make_frame;
using testing::same_frame;

constexpr const char* kVcan = "vcan0";
constexpr auto kGenerous = std::chrono::seconds(2);

/// Skips the calling test unless AF_CAN works and vcan0 exists.
#define SKIP_WITHOUT_VCAN()                                                                     \
  do {                                                                                          \
    if (!socketcan_available()) {                                                               \
      GTEST_SKIP() << "AF_CAN is not available in this kernel, so SocketCAN cannot be tested "  \
                      "here; it runs where vcan0 exists (modprobe vcan && ip link add dev "     \
                      "vcan0 type vcan && ip link set up vcan0)";                               \
    }                                                                                           \
    if (if_nametoindex(kVcan) == 0) {                                                           \
      GTEST_SKIP() << "AF_CAN works but there is no vcan0 (ip link add dev vcan0 type vcan && " \
                      "ip link set up vcan0)";                                                  \
    }                                                                                           \
  } while (false)

TEST(SocketCan, OpenWithoutAfCanIsAClearError) {
  if (socketcan_available()) {
    GTEST_SKIP() << "this kernel has AF_CAN; the vcan0 tests cover opening";
  }

  auto bus = open_bus("socketcan:vcan0");

  ASSERT_FALSE(bus.has_value());
  EXPECT_NE(bus.error().message.find("'socketcan:vcan0'"), std::string::npos)
      << bus.error().message;
  EXPECT_NE(bus.error().message.find("AF_CAN is not available in this kernel"), std::string::npos)
      << bus.error().message;
  EXPECT_NE(bus.error().message.find("caneth:"), std::string::npos) << bus.error().message;
}

TEST(SocketCan, MissingInterfaceIsAClearError) {
  if (!socketcan_available()) {
    GTEST_SKIP() << "AF_CAN is not available in this kernel; OpenWithoutAfCanIsAClearError "
                    "covers the error path here";
  }

  auto bus = open_bus("socketcan:nosuchcan9");

  ASSERT_FALSE(bus.has_value());
  EXPECT_NE(bus.error().message.find("no network interface 'nosuchcan9'"), std::string::npos)
      << bus.error().message;
}

TEST(SocketCan, FramesTravelOverVcanWithKernelStamps) {
  SKIP_WITHOUT_VCAN();
  auto sender = open_bus("socketcan:vcan0");
  auto receiver = open_bus("socketcan:vcan0");
  ASSERT_TRUE(sender.has_value()) << sender.error().message;
  ASSERT_TRUE(receiver.has_value()) << receiver.error().message;
  CanFrame extended = make_frame(0x1ABCDEF0, 8, 0x10);
  extended.extended = true;
  CanFrame rtr = make_frame(0x701, 1);
  rtr.rtr = true;
  rtr.data = {};
  const std::array frames = {make_frame(0x181, 3, 0xA0), extended, rtr};
  const std::int64_t before_ns = monotonic_now_ns();

  ASSERT_EQ((*sender)->send_batch(frames), BusStatus::kOk);
  for (const CanFrame& expected : frames) {
    ReceivedFrame got;
    ASSERT_EQ((*receiver)->receive(got, kGenerous), BusStatus::kOk);

    EXPECT_TRUE(same_frame(got.frame, expected)) << got.frame.id;
    EXPECT_GE(got.stamp_ns, before_ns - 1'000'000);
    EXPECT_LE(got.stamp_ns, monotonic_now_ns());
  }
  EXPECT_EQ((*sender)->stats().frames_sent, 3U);
  EXPECT_EQ((*receiver)->stats().frames_received, 3U);
}

TEST(SocketCan, FiltersSelectFrames) {
  SKIP_WITHOUT_VCAN();
  auto sender = open_bus("socketcan:vcan0");
  SocketCanOptions options;
  options.filters = {CanFilter{.id = 0x180, .mask = 0x780}};  // 0x180-0x1FF
  auto receiver = open_socketcan(kVcan, options);
  ASSERT_TRUE(sender.has_value()) << sender.error().message;
  ASSERT_TRUE(receiver.has_value()) << receiver.error().message;
  ReceivedFrame got;

  ASSERT_EQ((*sender)->send(make_frame(0x281, 1)), BusStatus::kOk);
  ASSERT_EQ((*sender)->send(make_frame(0x181, 1)), BusStatus::kOk);
  ASSERT_EQ((*receiver)->receive(got, kGenerous), BusStatus::kOk);

  EXPECT_EQ(got.frame.id, 0x181U);
  EXPECT_EQ((*receiver)->receive(got, milliseconds(20)), BusStatus::kTimeout);
}

TEST(SocketCan, TimeoutAndInvalidFrames) {
  SKIP_WITHOUT_VCAN();
  auto bus = open_bus("socketcan:vcan0");
  ASSERT_TRUE(bus.has_value()) << bus.error().message;
  ReceivedFrame got;

  const auto start = std::chrono::steady_clock::now();
  const BusStatus waited = (*bus)->receive(got, milliseconds(30));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  const BusStatus invalid = (*bus)->send(make_frame(0x800, 0));

  EXPECT_EQ(waited, BusStatus::kTimeout);
  EXPECT_GE(elapsed, milliseconds(30));
  EXPECT_EQ(invalid, BusStatus::kError);
  EXPECT_EQ((*bus)->stats().invalid_frames, 1U);
}

}  // namespace
}  // namespace mrac::can
