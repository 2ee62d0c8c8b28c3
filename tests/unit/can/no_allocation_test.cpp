// The hot paths of every bus allocate nothing once the bus is open. This binary replaces the
// global operator new to count allocations around the calls under test.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "loopback_pair.hpp"
#include "mrac/can/bus_log.hpp"
#include "mrac/can/caneth_codec.hpp"
#include "mrac/can/faulty_bus.hpp"
#include "scripted_bus.hpp"

namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

// The replacements below pair malloc with free; GCC's -Wmismatched-new-delete cannot see that
// operator new is replaced too and warns when it inlines them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* memory = std::malloc(size == 0 ? 1 : size)) {
    return memory;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
#pragma GCC diagnostic pop

namespace mrac::can {
namespace {

using std::chrono::milliseconds;
using testing::make_frame;

/// Runs cycles of a gateway-like exchange: a 12-frame batch out, every frame in.
std::uint64_t allocations_during_cycles(CanBus& sender, CanBus& receiver, int cycles,
                                        std::chrono::nanoseconds timeout = milliseconds(500)) {
  std::array<CanFrame, 12> batch{};
  for (std::size_t i = 0; i < batch.size(); ++i) {
    batch[i] = make_frame(0x181 + static_cast<std::uint32_t>(i), 8, static_cast<std::uint8_t>(i));
  }
  ReceivedFrame frame;
  int received = 0;
  const std::uint64_t before = g_allocations.load();
  for (int cycle = 0; cycle < cycles; ++cycle) {
    sender.send_batch(batch);
    sender.send(batch[0]);
    for (std::size_t i = 0; i < batch.size() + 1; ++i) {
      received += receiver.receive(frame, timeout) == BusStatus::kOk ? 1 : 0;
    }
    receiver.receive(frame, std::chrono::nanoseconds(0));
  }
  const std::uint64_t after = g_allocations.load();
  EXPECT_GT(received, 0);
  return after - before;
}

TEST(NoAllocation, CanEthSendAndReceive) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";
  allocations_during_cycles(*pair.a, *pair.b, 2);  // warm-up

  EXPECT_EQ(allocations_during_cycles(*pair.a, *pair.b, 200), 0U);
  EXPECT_EQ(pair.b->stats().frames_received, 202U * 13U);
}

TEST(NoAllocation, CanEthDropsForeignDatagrams) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";
  const int foreign_fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(foreign_fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(pair.port_b);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> bytes{};
  const CanFrame forged = make_frame(0x201, 4);
  const std::size_t size = encode_datagram(std::span<const CanFrame>(&forged, 1), bytes);
  for (int i = 0; i < 50; ++i) {
    sendto(foreign_fd, bytes.data(), size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  }
  close(foreign_fd);
  ReceivedFrame frame;

  const std::uint64_t before = g_allocations.load();
  const BusStatus status = pair.b->receive(frame, milliseconds(20));
  const std::uint64_t after = g_allocations.load();

  EXPECT_EQ(status, BusStatus::kTimeout);
  EXPECT_EQ(after - before, 0U);
  EXPECT_EQ(pair.b->stats().foreign_datagrams, 50U);
}

TEST(NoAllocation, LoggingAndFaultyDecorators) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";
  auto writer = BusLogWriter::open(::testing::TempDir() + "no_allocation_test.log", "can0");
  ASSERT_TRUE(writer.has_value()) << writer.error().message;
  auto logged = std::make_unique<BusLoggingBus>(std::move(pair.a), std::move(*writer));
  FaultConfig config;
  config.receive = FaultRates{.drop = 0.05,
                              .corrupt = 0.05,
                              .wrong_dlc = 0.05,
                              .unknown_id = 0.05,
                              .duplicate = 0.05,
                              .delay = 0.05};
  config.delay = milliseconds(1);
  auto faulty = FaultyBus::create(std::move(pair.b), config);
  ASSERT_TRUE(faulty.has_value()) << faulty.error().message;
  allocations_during_cycles(*logged, **faulty, 2, milliseconds(3));

  EXPECT_EQ(allocations_during_cycles(*logged, **faulty, 200, milliseconds(3)), 0U);
  EXPECT_GT(logged->writer().lines_logged(), 200U * 13U);
}

TEST(NoAllocation, CodecAndLogFormat) {
  std::array<CanFrame, kCanEthMaxFrames> frames{};
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> bytes{};
  std::array<char, kMaxLogLineBytes> line{};
  const std::uint64_t before = g_allocations.load();

  const std::size_t size = encode_datagram(frames, bytes);
  const DecodeResult result =
      decode_datagram(std::span<const std::uint8_t>(bytes.data(), size), frames);
  const std::size_t length = format_log_line(frames[0], 1, "can0", line);

  EXPECT_EQ(g_allocations.load() - before, 0U);
  EXPECT_EQ(result.count, kCanEthMaxFrames);
  EXPECT_GT(length, 0U);
}

}  // namespace
}  // namespace mrac::can
