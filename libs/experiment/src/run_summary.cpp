#include <algorithm>
#include <cmath>

#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {

RunSummary summarise(const std::vector<CycleRecord>& cycles, double window_start_s) noexcept {
  RunSummary summary;
  JointValues sum_sq_deg2{};
  JointValues sum_sq_full_deg2{};
  std::size_t window_count = 0;
  for (const CycleRecord& record : cycles) {
    const bool in_window = record.t_s > window_start_s;
    window_count += in_window ? 1U : 0U;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double e2 = record.e_deg[j] * record.e_deg[j];
      sum_sq_full_deg2[j] += e2;
      sum_sq_deg2[j] += in_window ? e2 : 0.0;
      summary.max_abs_u_v[j] = std::max(summary.max_abs_u_v[j], std::abs(record.u_v[j]));
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    summary.rms_deg[j] = window_count > 0
                             ? std::sqrt(sum_sq_deg2[j] / static_cast<double>(window_count))
                             : std::nan("");
    summary.rms_full_deg[j] =
        cycles.empty() ? std::nan("")
                       : std::sqrt(sum_sq_full_deg2[j] / static_cast<double>(cycles.size()));
  }
  return summary;
}

}  // namespace mrac::experiment
