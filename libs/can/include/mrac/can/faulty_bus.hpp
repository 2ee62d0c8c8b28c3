#pragma once
/// A fault-injecting bus decorator for tests: with a seeded RNG it drops, delays, duplicates
/// and corrupts frames, changes DLCs and injects frames with an unknown id, in either
/// direction, and counts everything it did.
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <span>

#include "mrac/can/can_bus.hpp"
#include "mrac/can/fixed_ring.hpp"

namespace mrac::can {

/// Per-frame probabilities, each in [0, 1], drawn independently in this order: drop (the frame
/// is gone, nothing else happens), corrupt (one data bit flipped, if DLC > 0), wrong DLC
/// (another DLC in 0-8), unknown id (an extra frame follows), duplicate, delay.
struct FaultRates {
  double drop = 0.0;
  double corrupt = 0.0;
  double wrong_dlc = 0.0;
  double unknown_id = 0.0;
  double duplicate = 0.0;
  double delay = 0.0;
};

struct FaultConfig {
  std::uint64_t seed = 1;
  FaultRates receive;  ///< applied to frames coming from the inner bus
  FaultRates send;     ///< applied to frames going to the inner bus
  std::chrono::nanoseconds delay{std::chrono::milliseconds(5)};  ///< hold time of a delayed frame
  CanFrame unknown_frame{.id = 0x7F0, .dlc = 2, .data = {0xBA, 0xD0}};  ///< what is injected
};

/// What the decorator did in one direction.
struct FaultCounts {
  std::uint64_t frames = 0;  ///< frames that went through the fault stage
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t dlc_changed = 0;
  std::uint64_t injected = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t delayed = 0;
  std::uint64_t queue_overflows = 0;  ///< a duplicate, injection or delay lost to a full queue
};

/// Wraps a bus. A delayed received frame is handed out by a later receive() once its time has
/// come; a delayed sent frame goes out with a later send() (on `clock_ns`, CLOCK_MONOTONIC by
/// default). The two directions keep separate state (and RNGs seeded from `seed`), so one
/// thread may send while another receives, as on any CanBus.
class FaultyBus final : public CanBus {
 public:
  static constexpr std::size_t kQueueFrames = 256;

  /// Rejects rates outside [0, 1], a negative delay and an invalid unknown frame.
  static Result<std::unique_ptr<FaultyBus>> create(
      std::unique_ptr<CanBus> inner, const FaultConfig& config,
      std::int64_t (*clock_ns)() noexcept = &monotonic_now_ns);

  BusStatus send(const CanFrame& frame) noexcept override;
  BusStatus send_batch(std::span<const CanFrame> frames) noexcept override;
  BusStatus receive(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept override;
  BusStats stats() const noexcept override { return inner_->stats(); }
  int poll_fd() const noexcept override { return inner_->poll_fd(); }
  std::string_view uri() const noexcept override { return inner_->uri(); }

  const FaultCounts& received_faults() const noexcept { return receive_.counts; }
  const FaultCounts& sent_faults() const noexcept { return send_.counts; }

 private:
  struct HeldFrame {
    ReceivedFrame received;
    std::int64_t release_ns = 0;
  };
  struct Outcome {
    bool drop = false;
    bool delay = false;
    bool duplicate = false;
    bool inject = false;
  };
  struct Direction {
    FaultRates rates;
    std::mt19937_64 rng;
    FaultCounts counts;
    FixedRing<ReceivedFrame, kQueueFrames> extras;  ///< duplicates and injections, due now
    FixedRing<HeldFrame, kQueueFrames> delayed;     ///< release times never decrease

    bool roll(double probability) noexcept;
    /// The fault stage: may modify `frame` and says what else happens to it.
    Outcome apply(CanFrame& frame) noexcept;
    /// Queues the duplicate, the injection and the delay that `outcome` asks for.
    void queue(const Outcome& outcome, const ReceivedFrame& frame, const CanFrame& unknown,
               std::int64_t release_ns) noexcept;
  };

  FaultyBus(std::unique_ptr<CanBus> inner, const FaultConfig& config,
            std::int64_t (*clock_ns)() noexcept) noexcept;

  /// Sends the frames queued for the inner bus that are due at `now_ns`.
  BusStatus flush_sends(std::int64_t now_ns) noexcept;

  std::unique_ptr<CanBus> inner_;
  CanFrame unknown_frame_;
  std::int64_t delay_ns_;
  std::int64_t (*clock_ns_)() noexcept;
  Direction receive_;  ///< touched by receive() only
  Direction send_;     ///< touched by send() and send_batch() only
};

}  // namespace mrac::can
