// Costs of the CAN-ETH codec, the loopback transport and the bus log formatter.
#include <benchmark/benchmark.h>

#include <array>

#include "loopback_pair.hpp"
#include "mrac/can/bus_log.hpp"
#include "mrac/can/caneth_codec.hpp"
#include "scripted_bus.hpp"

namespace mrac::can {
namespace {

std::array<CanFrame, kCanEthMaxFrames> sample_frames() {
  std::array<CanFrame, kCanEthMaxFrames> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i] =
        testing::make_frame(0x181 + static_cast<std::uint32_t>(i), 8, static_cast<std::uint8_t>(i));
  }
  return frames;
}

void BM_Encode16Frames(benchmark::State& state) {
  const auto frames = sample_frames();
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_datagram(frames, bytes));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Encode16Frames);

void BM_Decode16Frames(benchmark::State& state) {
  auto frames = sample_frames();
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> bytes{};
  const std::size_t size = encode_datagram(frames, bytes);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        decode_datagram(std::span<const std::uint8_t>(bytes.data(), size), frames));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Decode16Frames);

void BM_RejectBadLastFrame(benchmark::State& state) {
  auto frames = sample_frames();
  std::array<std::uint8_t, kCanEthMaxDatagramBytes> bytes{};
  const std::size_t size = encode_datagram(frames, bytes);
  bytes[size - 1] = 7;  // the last RTR flag
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        decode_datagram(std::span<const std::uint8_t>(bytes.data(), size), frames));
  }
}
BENCHMARK(BM_RejectBadLastFrame);

void BM_FormatLogLine(benchmark::State& state) {
  const CanFrame frame = sample_frames()[3];
  std::array<char, kMaxLogLineBytes> line{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(format_log_line(frame, 1'700'000'000'123'456'789, "can0", line));
  }
}
BENCHMARK(BM_FormatLogLine);

/// One frame from a to b and one back over 127.0.0.1: a SYNC-to-TPDO style round trip.
void BM_LoopbackRoundTrip(benchmark::State& state) {
  auto pair = testing::open_loopback_pair();
  if (!pair.a || !pair.b) {
    state.SkipWithError("no free UDP ports");
    return;
  }
  const CanFrame frame = sample_frames()[0];
  ReceivedFrame got;
  for (auto _ : state) {
    pair.a->send(frame);
    pair.b->receive(got, std::chrono::seconds(1));
    pair.b->send(got.frame);
    pair.a->receive(got, std::chrono::seconds(1));
  }
}
BENCHMARK(BM_LoopbackRoundTrip)->UseRealTime();

/// A 12-frame batch (one datagram) out and all 12 frames in.
void BM_LoopbackBatchOf12(benchmark::State& state) {
  auto pair = testing::open_loopback_pair();
  if (!pair.a || !pair.b) {
    state.SkipWithError("no free UDP ports");
    return;
  }
  const auto frames = sample_frames();
  const std::span<const CanFrame> batch(frames.data(), 12);
  ReceivedFrame got;
  for (auto _ : state) {
    pair.a->send_batch(batch);
    for (int i = 0; i < 12; ++i) {
      pair.b->receive(got, std::chrono::seconds(1));
    }
  }
  state.SetItemsProcessed(state.iterations() * 12);
}
BENCHMARK(BM_LoopbackBatchOf12)->UseRealTime();

}  // namespace
}  // namespace mrac::can
