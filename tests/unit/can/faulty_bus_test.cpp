#include "mrac/can/faulty_bus.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "scripted_bus.hpp"

namespace mrac::can {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;
using testing::make_frame;
using testing::same_frame;

constexpr int kFrames = 10'000;

struct Rig {
  testing::ScriptedBus* script = nullptr;
  std::unique_ptr<FaultyBus> bus;
};

Rig make_rig(const FaultConfig& config, int scripted_frames = 0) {
  testing::g_sim_now_ns = 1'000'000'000;
  auto inner = std::make_unique<testing::ScriptedBus>();
  Rig rig;
  rig.script = inner.get();
  for (int i = 0; i < scripted_frames; ++i) {
    inner->incoming.push_back(ReceivedFrame{
        make_frame(0x180 + static_cast<std::uint32_t>(i % 4), 8, static_cast<std::uint8_t>(i)),
        testing::g_sim_now_ns});
  }
  auto bus = FaultyBus::create(std::move(inner), config, &testing::sim_clock_ns);
  EXPECT_TRUE(bus.has_value()) << bus.error().message;
  rig.bus = std::move(*bus);
  return rig;
}

std::vector<ReceivedFrame> drain(CanBus& bus) {
  std::vector<ReceivedFrame> out;
  ReceivedFrame frame;
  while (bus.receive(frame, nanoseconds(0)) == BusStatus::kOk) {
    out.push_back(frame);
  }
  return out;
}

/// |observed - expected| within 5 standard deviations of a binomial count.
void expect_binomial(std::uint64_t observed, int trials, double p, const char* what) {
  const double mean = trials * p;
  const double sigma = std::sqrt(trials * p * (1.0 - p));
  EXPECT_NEAR(static_cast<double>(observed), mean, 5.0 * sigma + 1.0) << what;
}

TEST(FaultyBus, WithoutFaultsItIsTransparent) {
  Rig rig = make_rig(FaultConfig{}, 100);

  const std::vector<ReceivedFrame> got = drain(*rig.bus);
  ASSERT_EQ(rig.bus->send(make_frame(0x200, 2)), BusStatus::kOk);

  ASSERT_EQ(got.size(), 100U);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(same_frame(got[i].frame, make_frame(0x180 + static_cast<std::uint32_t>(i % 4), 8,
                                                    static_cast<std::uint8_t>(i))));
  }
  EXPECT_EQ(rig.bus->received_faults().frames, 100U);
  EXPECT_EQ(rig.bus->received_faults().dropped, 0U);
  ASSERT_EQ(rig.script->sent.size(), 1U);
  EXPECT_TRUE(same_frame(rig.script->sent[0], make_frame(0x200, 2)));
}

TEST(FaultyBus, DropsTheConfiguredFractionReproducibly) {
  for (const double rate : {0.01, 0.1}) {
    FaultConfig config;
    config.seed = 42;
    config.receive.drop = rate;
    Rig first = make_rig(config, kFrames);
    Rig second = make_rig(config, kFrames);
    config.seed = 43;
    Rig other_seed = make_rig(config, kFrames);

    const std::size_t delivered = drain(*first.bus).size();
    drain(*second.bus);
    drain(*other_seed.bus);

    const FaultCounts& counts = first.bus->received_faults();
    expect_binomial(counts.dropped, kFrames, rate, "dropped");
    EXPECT_EQ(delivered + counts.dropped, static_cast<std::size_t>(kFrames));
    EXPECT_EQ(second.bus->received_faults().dropped, counts.dropped) << "same seed, same faults";
    EXPECT_NE(other_seed.bus->received_faults().dropped, counts.dropped);
  }
}

TEST(FaultyBus, DropsSentFrames) {
  FaultConfig config;
  config.send.drop = 0.1;
  Rig rig = make_rig(config);

  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(rig.bus->send(make_frame(0x200, 1)), BusStatus::kOk);
  }

  const FaultCounts& counts = rig.bus->sent_faults();
  expect_binomial(counts.dropped, kFrames, 0.1, "dropped");
  EXPECT_EQ(rig.script->sent.size() + counts.dropped, static_cast<std::size_t>(kFrames));
  EXPECT_EQ(rig.bus->received_faults().frames, 0U);
}

TEST(FaultyBus, CorruptionFlipsExactlyOnePayloadBit) {
  FaultConfig config;
  config.receive.corrupt = 0.5;
  Rig rig = make_rig(config, kFrames);

  const std::vector<ReceivedFrame> got = drain(*rig.bus);

  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  std::uint64_t changed = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const CanFrame original =
        make_frame(0x180 + static_cast<std::uint32_t>(i % 4), 8, static_cast<std::uint8_t>(i));
    int flipped_bits = 0;
    for (std::size_t k = 0; k < 8; ++k) {
      flipped_bits += std::popcount(static_cast<unsigned>(got[i].frame.data[k] ^ original.data[k]));
    }
    EXPECT_LE(flipped_bits, 1);
    EXPECT_EQ(got[i].frame.id, original.id);
    EXPECT_EQ(got[i].frame.dlc, original.dlc);
    changed += static_cast<std::uint64_t>(flipped_bits);
  }
  EXPECT_EQ(changed, rig.bus->received_faults().corrupted);
  expect_binomial(changed, kFrames, 0.5, "corrupted");
}

TEST(FaultyBus, WrongDlcIsAlwaysADifferentValidDlc) {
  FaultConfig config;
  config.receive.wrong_dlc = 1.0;
  Rig rig = make_rig(config, 1000);

  const std::vector<ReceivedFrame> got = drain(*rig.bus);

  ASSERT_EQ(got.size(), 1000U);
  for (const ReceivedFrame& frame : got) {
    EXPECT_NE(frame.frame.dlc, 8);
    EXPECT_LE(frame.frame.dlc, kMaxDlc);
  }
  EXPECT_EQ(rig.bus->received_faults().dlc_changed, 1000U);
}

TEST(FaultyBus, DuplicatesFollowTheOriginal) {
  FaultConfig config;
  config.receive.duplicate = 1.0;
  Rig rig = make_rig(config, 10);

  const std::vector<ReceivedFrame> got = drain(*rig.bus);

  ASSERT_EQ(got.size(), 20U);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_TRUE(same_frame(got[2 * i].frame, got[2 * i + 1].frame)) << i;
  }
  EXPECT_EQ(rig.bus->received_faults().duplicated, 10U);
}

TEST(FaultyBus, InjectsTheUnknownFrameInBothDirections) {
  FaultConfig config;
  config.receive.unknown_id = 1.0;
  config.send.unknown_id = 1.0;
  Rig rig = make_rig(config, 3);

  const std::vector<ReceivedFrame> got = drain(*rig.bus);
  ASSERT_EQ(rig.bus->send(make_frame(0x201, 1)), BusStatus::kOk);

  ASSERT_EQ(got.size(), 6U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(got[2 * i].frame.id, 0x180U + i);
    EXPECT_TRUE(same_frame(got[2 * i + 1].frame, config.unknown_frame));
  }
  ASSERT_EQ(rig.script->sent.size(), 2U);
  EXPECT_EQ(rig.script->sent[0].id, 0x201U);
  EXPECT_TRUE(same_frame(rig.script->sent[1], config.unknown_frame));
  EXPECT_EQ(rig.bus->received_faults().injected, 3U);
  EXPECT_EQ(rig.bus->sent_faults().injected, 1U);
}

TEST(FaultyBus, DelayedFrameArrivesAfterExactlyTheDelay) {
  FaultConfig config;
  config.receive.delay = 1.0;
  config.delay = milliseconds(5);
  Rig rig = make_rig(config, 1);
  const std::int64_t start_ns = testing::g_sim_now_ns;
  ReceivedFrame got;

  const BusStatus polled = rig.bus->receive(got, nanoseconds(0));
  const BusStatus short_wait = rig.bus->receive(got, milliseconds(2));
  const std::int64_t after_short_ns = testing::g_sim_now_ns;
  const BusStatus long_wait = rig.bus->receive(got, milliseconds(100));

  EXPECT_EQ(polled, BusStatus::kTimeout);
  EXPECT_EQ(short_wait, BusStatus::kTimeout);
  EXPECT_EQ(after_short_ns - start_ns, 2'000'000);
  ASSERT_EQ(long_wait, BusStatus::kOk);
  EXPECT_EQ(testing::g_sim_now_ns - start_ns, 5'000'000) << "released when due, not at timeout";
  EXPECT_EQ(got.frame.id, 0x180U);
  EXPECT_EQ(rig.bus->received_faults().delayed, 1U);
}

TEST(FaultyBus, DelayedSendGoesOutWithALaterSend) {
  FaultConfig config;
  config.send.delay = 1.0;
  config.delay = milliseconds(5);
  Rig rig = make_rig(config);

  ASSERT_EQ(rig.bus->send(make_frame(0x201, 1)), BusStatus::kOk);
  const std::size_t sent_at_once = rig.script->sent.size();
  testing::g_sim_now_ns += 5'000'000;
  ASSERT_EQ(rig.bus->send(make_frame(0x202, 1)), BusStatus::kOk);

  EXPECT_EQ(sent_at_once, 0U);
  ASSERT_EQ(rig.script->sent.size(), 1U);
  EXPECT_EQ(rig.script->sent[0].id, 0x201U);
  EXPECT_EQ(rig.bus->sent_faults().delayed, 2U);
}

TEST(FaultyBus, BatchStaysABatch) {
  FaultConfig config;
  config.send.duplicate = 1.0;
  Rig rig = make_rig(config);
  std::vector<CanFrame> batch;
  for (std::uint32_t i = 0; i < 8; ++i) {
    batch.push_back(make_frame(0x201 + i, 1));
  }

  ASSERT_EQ(rig.bus->send_batch(batch), BusStatus::kOk);

  EXPECT_EQ(rig.script->sent.size(), 16U);
  EXPECT_EQ(rig.script->batch_sizes, (std::vector<std::size_t>{16}));
}

TEST(FaultyBus, QueueOverflowIsCounted) {
  FaultConfig config;
  config.receive.delay = 1.0;
  config.delay = std::chrono::seconds(1);
  Rig rig = make_rig(config, static_cast<int>(FaultyBus::kQueueFrames) + 10);

  drain(*rig.bus);

  EXPECT_EQ(rig.bus->received_faults().queue_overflows, 10U);
  EXPECT_EQ(rig.bus->received_faults().delayed, FaultyBus::kQueueFrames + 10);
}

TEST(FaultyBus, RejectsBadConfiguration) {
  FaultConfig rate;
  rate.receive.drop = 1.5;
  FaultConfig delay;
  delay.delay = nanoseconds(-1);
  FaultConfig frame;
  frame.unknown_frame.id = 0x800;

  auto bad_rate = FaultyBus::create(std::make_unique<testing::ScriptedBus>(), rate);
  auto bad_delay = FaultyBus::create(std::make_unique<testing::ScriptedBus>(), delay);
  auto bad_frame = FaultyBus::create(std::make_unique<testing::ScriptedBus>(), frame);

  ASSERT_FALSE(bad_rate.has_value());
  EXPECT_NE(bad_rate.error().message.find("receive.drop: 1.5"), std::string::npos)
      << bad_rate.error().message;
  ASSERT_FALSE(bad_delay.has_value());
  EXPECT_NE(bad_delay.error().message.find("negative"), std::string::npos);
  ASSERT_FALSE(bad_frame.has_value());
  EXPECT_NE(bad_frame.error().message.find("unknown_frame"), std::string::npos);
}

}  // namespace
}  // namespace mrac::can
