#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <vector>

#include "loopback_pair.hpp"
#include "mrac/can/bus_log.hpp"
#include "mrac/can/can_bus.hpp"
#include "mrac/can/caneth_codec.hpp"
#include "mrac/can/faulty_bus.hpp"
#include "scripted_bus.hpp"

namespace mrac::can {
namespace {

using std::chrono::milliseconds;
using testing::make_frame;
using testing::same_frame;

constexpr auto kGenerous = std::chrono::seconds(2);

/// Sends raw bytes from socket `fd` to a port on 127.0.0.1.
void send_raw_from(int fd, std::uint16_t port, std::span<const std::uint8_t> bytes) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const auto sent =
      sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  ASSERT_EQ(sent, static_cast<ssize_t>(bytes.size()));
}

/// Sends raw bytes as the bus's peer `from` would (from its socket), as a broken peer would.
void send_raw_as_peer(const CanBus& from, std::uint16_t port, std::span<const std::uint8_t> bytes) {
  send_raw_from(from.poll_fd(), port, bytes);
}

/// A UDP socket of a third party: bound to `ipv4:port` (host order), or unbound (0, 0), in
/// which case the kernel sends from 127.0.0.1 and an ephemeral port. Closed on destruction.
class ForeignSender {
 public:
  explicit ForeignSender(std::uint32_t ipv4 = 0, std::uint16_t port = 0)
      : fd_(socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    if (fd_ >= 0 && ipv4 != 0) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      local.sin_port = htons(port);
      local.sin_addr.s_addr = htonl(ipv4);
      bound_ = bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) == 0;
    } else {
      bound_ = fd_ >= 0;
    }
  }
  ~ForeignSender() {
    if (fd_ >= 0) {
      close(fd_);
    }
  }
  ForeignSender(const ForeignSender&) = delete;
  ForeignSender& operator=(const ForeignSender&) = delete;
  ForeignSender(ForeignSender&&) = delete;
  ForeignSender& operator=(ForeignSender&&) = delete;

  bool ok() const { return bound_; }
  void send(std::uint16_t port, std::span<const std::uint8_t> bytes) const {
    send_raw_from(fd_, port, bytes);
  }

 private:
  int fd_;
  bool bound_ = false;
};

/// A valid CAN-ETH datagram holding `frames`.
std::vector<std::uint8_t> datagram_of(std::span<const CanFrame> frames) {
  std::vector<std::uint8_t> bytes(kCanEthMaxDatagramBytes);
  bytes.resize(encode_datagram(frames, bytes));
  return bytes;
}

class CanEthBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pair_ = testing::open_loopback_pair();
    ASSERT_TRUE(pair_.a && pair_.b) << "no free pair of UDP ports in 42000-47999";
  }
  CanBus& a() { return *pair_.a; }
  CanBus& b() { return *pair_.b; }

  testing::LoopbackPair pair_;
};

TEST_F(CanEthBusTest, SingleFramesTravelBothWaysWithMonotonicStamps) {
  CanFrame extended = make_frame(0x1ABCDEF0, 8, 0x10);
  extended.extended = true;
  const CanFrame standard = make_frame(0x181, 3, 0xA0);
  ReceivedFrame at_b;
  ReceivedFrame at_a;
  const std::int64_t before_ns = monotonic_now_ns();

  ASSERT_EQ(a().send(extended), BusStatus::kOk);
  ASSERT_EQ(b().receive(at_b, kGenerous), BusStatus::kOk);
  ASSERT_EQ(b().send(standard), BusStatus::kOk);
  ASSERT_EQ(a().receive(at_a, kGenerous), BusStatus::kOk);
  const std::int64_t after_ns = monotonic_now_ns();

  EXPECT_TRUE(same_frame(at_b.frame, extended));
  EXPECT_TRUE(same_frame(at_a.frame, standard));
  EXPECT_GE(at_b.stamp_ns, before_ns);
  EXPECT_LE(at_b.stamp_ns, at_a.stamp_ns);
  EXPECT_LE(at_a.stamp_ns, after_ns);
  EXPECT_EQ(a().stats().frames_sent, 1U);
  EXPECT_EQ(a().stats().datagrams_sent, 1U);
  EXPECT_EQ(b().stats().frames_received, 1U);
  EXPECT_EQ(b().stats().datagrams_received, 1U);
}

TEST_F(CanEthBusTest, ThirteenFrameBatchIsOneDatagramHandedOutInOrder) {
  std::vector<CanFrame> batch;
  for (std::uint32_t i = 0; i < 13; ++i) {
    batch.push_back(make_frame(0x200 + i, static_cast<std::uint8_t>(i % 9), 0x30));
  }
  std::vector<CanFrame> received;
  ReceivedFrame frame;

  ASSERT_EQ(a().send_batch(batch), BusStatus::kOk);
  while (received.size() < 13 && b().receive(frame, kGenerous) == BusStatus::kOk) {
    received.push_back(frame.frame);
  }
  const BusStatus after_batch = b().receive(frame, std::chrono::nanoseconds(0));

  ASSERT_EQ(received.size(), 13U);
  for (std::size_t i = 0; i < 13; ++i) {
    EXPECT_TRUE(same_frame(received[i], batch[i])) << i;
  }
  EXPECT_EQ(after_batch, BusStatus::kTimeout);
  EXPECT_EQ(a().stats().datagrams_sent, 1U);
  EXPECT_EQ(a().stats().frames_sent, 13U);
  EXPECT_EQ(b().stats().datagrams_received, 1U);
  EXPECT_EQ(b().stats().frames_received, 13U);
}

TEST_F(CanEthBusTest, FortyFramesTakeThreeDatagrams) {
  std::vector<CanFrame> batch(40, make_frame(0x300, 1));
  ReceivedFrame frame;
  int received = 0;

  ASSERT_EQ(a().send_batch(batch), BusStatus::kOk);
  while (received < 40 && b().receive(frame, kGenerous) == BusStatus::kOk) {
    ++received;
  }

  EXPECT_EQ(received, 40);
  EXPECT_EQ(a().stats().datagrams_sent, 3U);
  EXPECT_EQ(b().stats().datagrams_received, 3U);
}

TEST_F(CanEthBusTest, ReceiveHonoursItsTimeout) {
  ReceivedFrame frame;
  frame.stamp_ns = -7;

  const auto start = std::chrono::steady_clock::now();
  const BusStatus polled = b().receive(frame, std::chrono::nanoseconds(0));
  const auto after_poll = std::chrono::steady_clock::now();
  const BusStatus waited = b().receive(frame, milliseconds(50));
  const auto after_wait = std::chrono::steady_clock::now();

  EXPECT_EQ(polled, BusStatus::kTimeout);
  EXPECT_EQ(waited, BusStatus::kTimeout);
  EXPECT_LT(after_poll - start, milliseconds(20));
  EXPECT_GE(after_wait - after_poll, milliseconds(50));
  EXPECT_LT(after_wait - after_poll, milliseconds(50) * 5);
  EXPECT_EQ(frame.stamp_ns, -7) << "a timeout must leave the output alone";
}

TEST_F(CanEthBusTest, MalformedDatagramsAreCountedAndNeverDelivered) {
  const std::array<std::uint8_t, 5> garbage = {1, 2, 3, 4, 5};
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> bad{};
  const CanFrame good = make_frame(0x123, 2, 0x77);
  encode_datagram(std::span<const CanFrame>(&good, 1), bad);
  bad[10 + 4] = 9;  // DLC 9
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> oversize{};
  ReceivedFrame frame;

  send_raw_as_peer(a(), pair_.port_b, garbage);
  send_raw_as_peer(a(), pair_.port_b,
                   std::span<const std::uint8_t>(bad.data(), caneth_datagram_bytes(1)));
  send_raw_as_peer(a(), pair_.port_b, oversize);  // 250 zero bytes
  ASSERT_EQ(a().send(good), BusStatus::kOk);
  const BusStatus status = b().receive(frame, kGenerous);

  ASSERT_EQ(status, BusStatus::kOk);
  EXPECT_TRUE(same_frame(frame.frame, good));
  const BusStats stats = b().stats();
  EXPECT_EQ(stats.datagrams_received, 4U);
  EXPECT_EQ(stats.malformed_datagrams, 3U);
  EXPECT_EQ(stats.foreign_datagrams, 0U);
  EXPECT_EQ(stats.frames_received, 1U);
  EXPECT_EQ(stats.receive_errors, 0U);
}

TEST_F(CanEthBusTest, DatagramsFromAnotherPortOrAddressAreCountedAndNeverDelivered) {
  // The outside probe (docs/can-protocol.md, "Only the peer is heard"): a valid SDO write and an RPDO, from a third party.
  const std::array forged = {make_frame(0x601, 8, 0x2B), make_frame(0x201, 4, 0x88)};
  const std::vector<std::uint8_t> bytes = datagram_of(forged);
  const ForeignSender other_port;                               // 127.0.0.1:<ephemeral>
  const ForeignSender other_address(0x7F000002, pair_.port_a);  // 127.0.0.2:<the peer's port>
  ASSERT_TRUE(other_port.ok());
  ASSERT_TRUE(other_address.ok()) << "cannot bind 127.0.0.2:" << pair_.port_a;
  const CanFrame good = make_frame(0x181, 8, 0x10);
  ReceivedFrame frame;

  other_port.send(pair_.port_b, bytes);
  other_address.send(pair_.port_b, bytes);
  ASSERT_EQ(a().send(good), BusStatus::kOk);
  const BusStatus first = b().receive(frame, kGenerous);
  const ReceivedFrame delivered = frame;
  const BusStatus second = b().receive(frame, milliseconds(20));

  ASSERT_EQ(first, BusStatus::kOk);
  EXPECT_TRUE(same_frame(delivered.frame, good)) << "the peer's frame, not a forged one";
  EXPECT_EQ(second, BusStatus::kTimeout) << "a forged frame was delivered";
  const BusStats stats = b().stats();
  EXPECT_EQ(stats.foreign_datagrams, 2U);
  EXPECT_EQ(stats.datagrams_received, 3U);
  EXPECT_EQ(stats.frames_received, 1U);
  EXPECT_EQ(stats.malformed_datagrams, 0U) << "a foreign datagram is not decoded";
  EXPECT_EQ(a().stats().foreign_datagrams, 0U);
}

TEST_F(CanEthBusTest, TheOtherDirectionFiltersToo) {
  const ForeignSender other_port;
  ASSERT_TRUE(other_port.ok());
  const CanFrame forged = make_frame(0x181, 8, 0x55);
  const CanFrame good = make_frame(0x080, 0);
  ReceivedFrame frame;

  other_port.send(pair_.port_a, datagram_of(std::span<const CanFrame>(&forged, 1)));
  ASSERT_EQ(b().send(good), BusStatus::kOk);
  ASSERT_EQ(a().receive(frame, kGenerous), BusStatus::kOk);

  EXPECT_TRUE(same_frame(frame.frame, good));
  EXPECT_EQ(a().stats().foreign_datagrams, 1U);
  EXPECT_EQ(a().stats().frames_received, 1U);
}

TEST_F(CanEthBusTest, AForeignFloodDoesNotHoldReceivePastItsDeadline) {
  const ForeignSender flooder;
  ASSERT_TRUE(flooder.ok());
  const CanFrame forged = make_frame(0x201, 4, 0x88);
  const std::vector<std::uint8_t> bytes = datagram_of(std::span<const CanFrame>(&forged, 1));
  constexpr std::uint64_t kFlood = 1000;  // more than the receive buffer holds
  for (std::uint64_t i = 0; i < kFlood; ++i) {
    flooder.send(pair_.port_b, bytes);
  }
  ReceivedFrame frame;

  const auto start = std::chrono::steady_clock::now();
  const BusStatus polled = b().receive(frame, std::chrono::nanoseconds(0));
  const auto after_poll = std::chrono::steady_clock::now();
  const std::uint64_t read_by_poll = b().stats().foreign_datagrams;
  ASSERT_EQ(a().send(make_frame(0x181, 1)), BusStatus::kOk);
  BusStatus status = BusStatus::kTimeout;
  int calls = 0;
  while (status == BusStatus::kTimeout && ++calls < 1000) {
    status = b().receive(frame, milliseconds(1));
  }

  EXPECT_EQ(polled, BusStatus::kTimeout);
  EXPECT_LT(after_poll - start, milliseconds(20));
  EXPECT_GE(read_by_poll, 64U) << "at least kMinReadsPerCall datagrams per call";
  ASSERT_EQ(status, BusStatus::kOk) << "the peer's frame after the flood";
  EXPECT_EQ(frame.frame.id, 0x181U);
  const BusStats stats = b().stats();
  // The kernel reports what it dropped with the next datagram it queued (the peer's).
  EXPECT_EQ(stats.foreign_datagrams + stats.queue_overflows, kFlood);
  EXPECT_EQ(stats.frames_received, 1U);
}

TEST_F(CanEthBusTest, InvalidFramesAreRefusedAndTheRestOfTheBatchIsSent) {
  const CanFrame bad_id = make_frame(0x800, 0);
  CanFrame error_frame = make_frame(0x004, 8);
  error_frame.error = true;
  const std::array batch = {make_frame(0x181, 1), bad_id, make_frame(0x182, 2)};
  ReceivedFrame first;
  ReceivedFrame second;

  const BusStatus single = a().send(bad_id);
  const BusStatus error = a().send(error_frame);
  const BusStatus mixed = a().send_batch(batch);
  ASSERT_EQ(b().receive(first, kGenerous), BusStatus::kOk);
  ASSERT_EQ(b().receive(second, kGenerous), BusStatus::kOk);

  EXPECT_EQ(single, BusStatus::kError);
  EXPECT_EQ(error, BusStatus::kError);
  EXPECT_EQ(mixed, BusStatus::kError);
  EXPECT_EQ(first.frame.id, 0x181U);
  EXPECT_EQ(second.frame.id, 0x182U);
  EXPECT_EQ(a().stats().invalid_frames, 3U);
  EXPECT_EQ(a().stats().datagrams_sent, 1U);
  EXPECT_EQ(a().stats().frames_sent, 2U);
}

TEST_F(CanEthBusTest, KernelDropsAreCountedAsQueueOverflows) {
  const int small = 2048;  // the kernel doubles it; a few datagrams fit
  ASSERT_EQ(setsockopt(b().poll_fd(), SOL_SOCKET, SO_RCVBUF, &small, sizeof(small)), 0);
  constexpr int kSent = 400;
  for (int i = 0; i < kSent; ++i) {
    ASSERT_EQ(a().send(make_frame(0x100, 1, static_cast<std::uint8_t>(i))), BusStatus::kOk);
  }
  ReceivedFrame frame;
  int received = 0;

  while (b().receive(frame, milliseconds(20)) == BusStatus::kOk) {
    ++received;
  }
  // The kernel reports the drop count with the next datagram it does queue.
  ASSERT_EQ(a().send(make_frame(0x101, 0)), BusStatus::kOk);
  ASSERT_EQ(b().receive(frame, kGenerous), BusStatus::kOk);
  ++received;

  const BusStats stats = b().stats();
  EXPECT_GT(stats.queue_overflows, 0U);
  EXPECT_EQ(static_cast<std::uint64_t>(received) + stats.queue_overflows,
            static_cast<std::uint64_t>(kSent + 1));
}

TEST_F(CanEthBusTest, EmptyBatchSendsNothing) {
  EXPECT_EQ(a().send_batch({}), BusStatus::kOk);
  EXPECT_EQ(a().stats().datagrams_sent, 0U);
}

TEST(CanEthBus, DecoratorsReportTheForeignDatagramsOfTheirBus) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";
  auto writer = BusLogWriter::open(::testing::TempDir() + "caneth_bus_test_foreign.log", "can0");
  ASSERT_TRUE(writer.has_value()) << writer.error().message;
  auto logged = std::make_unique<BusLoggingBus>(std::move(pair.b), std::move(*writer));
  const BusLoggingBus& logging = *logged;
  auto faulty = FaultyBus::create(std::move(logged), FaultConfig{});
  ASSERT_TRUE(faulty.has_value()) << faulty.error().message;
  const ForeignSender other;
  ASSERT_TRUE(other.ok());
  const CanFrame forged = make_frame(0x181, 8, 0x55);
  ReceivedFrame frame;

  other.send(pair.port_b, datagram_of(std::span<const CanFrame>(&forged, 1)));
  ASSERT_EQ(pair.a->send(make_frame(0x080, 0)), BusStatus::kOk);
  ASSERT_EQ((*faulty)->receive(frame, kGenerous), BusStatus::kOk);

  EXPECT_EQ(frame.frame.id, 0x080U);
  EXPECT_EQ((*faulty)->stats().foreign_datagrams, 1U);
  EXPECT_EQ(logging.stats().foreign_datagrams, 1U);
  EXPECT_EQ(logging.writer().lines_logged(), 1U) << "the forged frame is not in the bus log";
  EXPECT_EQ((*faulty)->received_faults().frames, 1U) << "the forged frame never reached it";
}

TEST(CanEthBus, PeerThatIsNotListeningIsNoError) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";
  const std::uint16_t port_b = pair.port_b;
  pair.b.reset();  // nobody listens on port_b any more
  ReceivedFrame frame;

  const BusStatus sent = pair.a->send(make_frame(0x080, 0));
  const BusStatus received = pair.a->receive(frame, milliseconds(10));

  EXPECT_EQ(sent, BusStatus::kOk) << "UDP to a closed port " << port_b;
  EXPECT_EQ(received, BusStatus::kTimeout) << "no ICMP error may surface on receive";
  EXPECT_EQ(pair.a->stats().receive_errors, 0U);
}

TEST(CanEthBus, PortInUseIsAClearError) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";
  const std::string uri =
      testing::caneth_uri(pair.port_a, static_cast<std::uint16_t>(pair.port_a + 7));

  auto again = open_bus(uri);

  ASSERT_FALSE(again.has_value());
  EXPECT_NE(again.error().message.find("'" + uri + "'"), std::string::npos)
      << again.error().message;
  EXPECT_NE(again.error().message.find("already in use"), std::string::npos)
      << again.error().message;
}

TEST(CanEthBus, ReportsItsUriAndAPollableFd) {
  auto pair = testing::open_loopback_pair();
  ASSERT_TRUE(pair.a && pair.b) << "no free pair of UDP ports in 42000-47999";

  EXPECT_EQ(pair.a->uri(), testing::caneth_uri(pair.port_a, pair.port_b));
  EXPECT_GE(pair.a->poll_fd(), 0);
  EXPECT_NE(pair.a->poll_fd(), pair.b->poll_fd());
}

}  // namespace
}  // namespace mrac::can
