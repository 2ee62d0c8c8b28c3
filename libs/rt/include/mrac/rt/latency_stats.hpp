#pragma once
/// Fixed-capacity sample store for latencies and jitter (ns). `add()` is real-time safe;
/// percentiles are computed off the hot path.
#include <cstdint>
#include <vector>

namespace mrac::rt {

struct Percentiles {
  std::uint64_t count = 0;
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

class LatencyStats {
 public:
  /// Keeps the most recent `capacity` samples (allocated here, never again).
  explicit LatencyStats(std::size_t capacity);

  /// Real-time: no allocation, locks or I/O.
  void add(std::int64_t value_ns) noexcept;

  /// Percentiles over the kept samples, in the unit given by dividing by `scale`
  /// (1000 for µs). Allocates: not for the hot path.
  Percentiles percentiles(double scale = 1.0) const;
  std::uint64_t total() const noexcept { return total_; }
  std::int64_t max_ns() const noexcept { return max_ns_; }
  void clear() noexcept;

 private:
  std::vector<std::int64_t> samples_;
  std::size_t next_ = 0;
  std::uint64_t total_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace mrac::rt
