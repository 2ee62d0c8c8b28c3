#include "mrac/rt/latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mrac::rt {

LatencyStats::LatencyStats(std::size_t capacity) : samples_(capacity == 0 ? 1 : capacity, 0) {}

void LatencyStats::add(std::int64_t value_ns) noexcept {
  samples_[next_] = value_ns;
  next_ = (next_ + 1) % samples_.size();
  ++total_;
  max_ns_ = std::max(max_ns_, value_ns);
}

void LatencyStats::clear() noexcept {
  next_ = 0;
  total_ = 0;
  max_ns_ = 0;
}

Percentiles LatencyStats::percentiles(double scale) const {
  Percentiles out;
  const std::size_t n = std::min<std::size_t>(total_, samples_.size());
  out.count = total_;
  if (n == 0) {
    return out;
  }
  std::vector<std::int64_t> sorted(samples_.begin(), samples_.begin() + static_cast<long>(n));
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double q) {
    const auto idx = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n))) - 1;
    return static_cast<double>(sorted[std::min(idx, n - 1)]) / scale;
  };
  out.p50 = at(0.50);
  out.p90 = at(0.90);
  out.p99 = at(0.99);
  out.p999 = at(0.999);
  out.max = static_cast<double>(sorted.back()) / scale;
  out.mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(n) / scale;
  return out;
}

}  // namespace mrac::rt
