#include "mrac/can/faulty_bus.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <utility>

namespace mrac::can {
namespace {

/// Past the deadline, a receive call swallows at most this many dropped or delayed frames, so
/// that a flood cannot hold the caller.
constexpr int kMaxSwallowedPerCall = 1024;

/// The two directions draw from different streams of the same seed.
constexpr std::uint64_t kSendStreamOffset = 0x9E3779B97F4A7C15ULL;

Result<void> check_rates(const FaultRates& rates, std::string_view direction) {
  const std::pair<std::string_view, double> named[] = {
      {"drop", rates.drop},           {"corrupt", rates.corrupt},
      {"wrong_dlc", rates.wrong_dlc}, {"unknown_id", rates.unknown_id},
      {"duplicate", rates.duplicate}, {"delay", rates.delay}};
  for (const auto& [name, rate] : named) {
    if (!(rate >= 0.0 && rate <= 1.0)) {
      char value[32];
      std::snprintf(value, sizeof(value), "%g", rate);
      return fail("faulty bus: " + std::string(direction) + "." + std::string(name) + ": " + value +
                  " is out of range [0, 1]");
    }
  }
  return {};
}

}  // namespace

Result<std::unique_ptr<FaultyBus>> FaultyBus::create(std::unique_ptr<CanBus> inner,
                                                     const FaultConfig& config,
                                                     std::int64_t (*clock_ns)() noexcept) {
  if (!inner || clock_ns == nullptr) {
    return fail("faulty bus: no inner bus or clock");
  }
  for (const auto& [rates, name] :
       {std::pair{config.receive, "receive"}, std::pair{config.send, "send"}}) {
    auto checked = check_rates(rates, name);
    if (!checked) {
      return std::unexpected(checked.error());
    }
  }
  if (config.delay.count() < 0) {
    return fail("faulty bus: delay: " + std::to_string(config.delay.count()) + " ns is negative");
  }
  if (!is_valid(config.unknown_frame) || config.unknown_frame.error) {
    return fail("faulty bus: unknown_frame is not a valid CAN frame");
  }
  return std::unique_ptr<FaultyBus>(new FaultyBus(std::move(inner), config, clock_ns));
}

FaultyBus::FaultyBus(std::unique_ptr<CanBus> inner, const FaultConfig& config,
                     std::int64_t (*clock_ns)() noexcept) noexcept
    : inner_(std::move(inner)),
      unknown_frame_(config.unknown_frame),
      delay_ns_(config.delay.count()),
      clock_ns_(clock_ns) {
  receive_.rates = config.receive;
  receive_.rng.seed(config.seed);
  send_.rates = config.send;
  send_.rng.seed(config.seed + kSendStreamOffset);
}

bool FaultyBus::Direction::roll(double probability) noexcept {
  if (probability <= 0.0) {
    return false;
  }
  // 53 random bits as a double in [0, 1): the same on every standard library.
  const double draw = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return draw < probability;
}

FaultyBus::Outcome FaultyBus::Direction::apply(CanFrame& frame) noexcept {
  ++counts.frames;
  Outcome outcome;
  if (roll(rates.drop)) {
    ++counts.dropped;
    outcome.drop = true;
    return outcome;
  }
  if (roll(rates.corrupt) && frame.dlc > 0 && !frame.rtr) {
    const std::uint64_t bit = rng() % (8U * frame.dlc);
    frame.data[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    ++counts.corrupted;
  }
  if (roll(rates.wrong_dlc)) {
    const auto offset = static_cast<std::uint8_t>(1 + rng() % kMaxDlc);  // 1-8, never 0
    frame.dlc = static_cast<std::uint8_t>((frame.dlc + offset) % (kMaxDlc + 1));
    ++counts.dlc_changed;
  }
  outcome.inject = roll(rates.unknown_id);
  outcome.duplicate = roll(rates.duplicate);
  outcome.delay = roll(rates.delay);
  return outcome;
}

void FaultyBus::Direction::queue(const Outcome& outcome, const ReceivedFrame& frame,
                                 const CanFrame& unknown, std::int64_t release_ns) noexcept {
  if (outcome.delay) {
    const HeldFrame held{.received = frame, .release_ns = release_ns};
    const bool kept = delayed.push(held) && (!outcome.duplicate || delayed.push(held));
    counts.queue_overflows += kept ? 0U : 1U;
    counts.delayed += 1;
  } else if (outcome.duplicate) {
    counts.queue_overflows += extras.push(frame) ? 0U : 1U;
  }
  counts.duplicated += outcome.duplicate ? 1U : 0U;
  if (outcome.inject) {
    const ReceivedFrame injected{.frame = unknown, .stamp_ns = frame.stamp_ns};
    counts.queue_overflows += extras.push(injected) ? 0U : 1U;
    ++counts.injected;
  }
}

BusStatus FaultyBus::receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept {
  const std::int64_t start_ns = clock_ns_();
  const std::int64_t deadline_ns = start_ns + std::max<std::int64_t>(0, timeout.count());
  std::int64_t now_ns = start_ns;
  int swallowed = 0;
  while (true) {
    if (receive_.extras.pop(out)) {
      return BusStatus::kOk;
    }
    const HeldFrame* held = receive_.delayed.front();
    if (held != nullptr && held->release_ns <= now_ns) {
      HeldFrame released;
      receive_.delayed.pop(released);
      out = released.received;
      out.stamp_ns = now_ns;  // a delayed frame is one that arrives late
      return BusStatus::kOk;
    }
    std::int64_t wait_ns = std::max<std::int64_t>(0, deadline_ns - now_ns);
    if (held != nullptr) {
      wait_ns = std::min(wait_ns, held->release_ns - now_ns);
    }
    ReceivedFrame received;
    const BusStatus status = inner_->receive(received, std::chrono::nanoseconds(wait_ns));
    now_ns = clock_ns_();
    if (status == BusStatus::kError) {
      return status;
    }
    if (status == BusStatus::kTimeout) {
      held = receive_.delayed.front();
      if (held == nullptr || held->release_ns > now_ns) {
        return BusStatus::kTimeout;
      }
      continue;
    }
    const Outcome outcome = receive_.apply(received.frame);
    if (!outcome.drop) {
      receive_.queue(outcome, received, unknown_frame_, now_ns + delay_ns_);
      if (!outcome.delay) {
        out = received;
        return BusStatus::kOk;
      }
    }
    if (++swallowed >= kMaxSwallowedPerCall && now_ns >= deadline_ns) {
      return BusStatus::kTimeout;
    }
  }
}

BusStatus FaultyBus::send(const CanFrame& frame) noexcept {
  return send_batch(std::span<const CanFrame>(&frame, 1));
}

BusStatus FaultyBus::send_batch(std::span<const CanFrame> frames) noexcept {
  const std::int64_t now_ns = clock_ns_();
  bool all_sent = flush_sends(now_ns) == BusStatus::kOk;
  // Each frame may become three (itself, a duplicate and an injection); send in chunks.
  std::array<CanFrame, 48> chunk;
  std::size_t used = 0;
  for (const CanFrame& original : frames) {
    CanFrame frame = original;
    const Outcome outcome = send_.apply(frame);
    if (outcome.drop) {
      continue;
    }
    const ReceivedFrame wrapped{.frame = frame, .stamp_ns = now_ns};
    send_.queue(outcome, wrapped, unknown_frame_, now_ns + delay_ns_);
    if (!outcome.delay) {
      chunk[used++] = frame;
    }
    ReceivedFrame extra;
    while (used < chunk.size() && send_.extras.pop(extra)) {
      chunk[used++] = extra.frame;
    }
    if (chunk.size() - used < 3) {
      all_sent =
          inner_->send_batch(std::span<const CanFrame>(chunk.data(), used)) == BusStatus::kOk &&
          all_sent;
      used = 0;
    }
  }
  if (used > 0) {
    all_sent =
        inner_->send_batch(std::span<const CanFrame>(chunk.data(), used)) == BusStatus::kOk &&
        all_sent;
  }
  return all_sent ? BusStatus::kOk : BusStatus::kError;
}

BusStatus FaultyBus::flush_sends(std::int64_t now_ns) noexcept {
  bool all_sent = true;
  HeldFrame held;
  while (send_.delayed.front() != nullptr && send_.delayed.front()->release_ns <= now_ns) {
    send_.delayed.pop(held);
    all_sent = inner_->send(held.received.frame) == BusStatus::kOk && all_sent;
  }
  return all_sent ? BusStatus::kOk : BusStatus::kError;
}

}  // namespace mrac::can
