#pragma once
/// Groups the growth of a running count (the bus's foreign datagrams) into bursts, so that a
/// flood is logged when it starts and when it ends, not once per datagram. Pure: the count and
/// the time come in.
#include <cstdint>

namespace mrac::arm_sim {

class CountBursts {
 public:
  enum class Edge : std::uint8_t {
    kNone,
    kStarted,  ///< the count grew outside a burst
    kEnded,    ///< the count has not grown for `quiet_ns`
  };

  /// A burst ends after `quiet_ns` without growth.
  explicit CountBursts(std::int64_t quiet_ns) noexcept : quiet_ns_(quiet_ns) {}

  /// Call often with the running count (it never decreases) and CLOCK_MONOTONIC ns.
  /// Real-time: no allocation, locks or I/O.
  Edge update(std::uint64_t total, std::int64_t now_ns) noexcept {
    if (total > total_) {
      const bool started = !active_;
      if (started) {
        active_ = true;
        burst_start_total_ = total_;
        burst_start_ns_ = now_ns;
      }
      total_ = total;
      last_growth_ns_ = now_ns;
      return started ? Edge::kStarted : Edge::kNone;
    }
    if (active_ && now_ns - last_growth_ns_ >= quiet_ns_) {
      active_ = false;
      return Edge::kEnded;
    }
    return Edge::kNone;
  }

  bool active() const noexcept { return active_; }
  std::uint64_t total() const noexcept { return total_; }
  /// The growth of the count in the current burst, or in the last one once it ended.
  std::uint64_t burst_count() const noexcept { return total_ - burst_start_total_; }
  /// From the first to the last growth seen in the current or last burst, in ns.
  std::int64_t burst_span_ns() const noexcept { return last_growth_ns_ - burst_start_ns_; }

 private:
  std::int64_t quiet_ns_;
  bool active_ = false;
  std::uint64_t total_ = 0;
  std::uint64_t burst_start_total_ = 0;
  std::int64_t burst_start_ns_ = 0;
  std::int64_t last_growth_ns_ = 0;
};

}  // namespace mrac::arm_sim
