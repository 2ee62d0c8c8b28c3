#pragma once
// What happens first when a Monte-Carlo run diverges (docs/experiment.md): read from the run's
// own cycles, per joint, up to the first |e| > 10°.
#include <vector>

#include "mrac/experiment/run_loop.hpp"

namespace mrac::experiment {

enum class OnsetCause {
  kNone,         ///< |e| never passed the limit
  kOscillation,  ///< a growing oscillation in e before any sustained saturation
  kSaturation,   ///< |u| held at the limit before |e| passed it, without a growing oscillation
  kDrift,        ///< neither: |e| grew without saturating or oscillating
};

/// "none", "oscillation", "saturation", "drift".
const char* onset_cause_name(OnsetCause cause) noexcept;

struct DivergenceOnset {
  OnsetCause cause = OnsetCause::kNone;
  double diverged_at_s = 0.0;       ///< first t with |e| > limit (NaN: never)
  double saturated_at_s = 0.0;      ///< start of the first ≥ 0.1 s at |u| = u_max (NaN: none)
  double saturated_s = 0.0;         ///< time at |u| = u_max before diverged_at_s [s]
  double oscillation_hz = 0.0;      ///< e's frequency in the 2 s before the first event (NaN)
  double oscillation_growth = 0.0;  ///< RMS of detrended e, last 1 s over the 1 s before it
  double oscillation_deg = 0.0;     ///< RMS of detrended e over the last 1 s [deg]
};

/// Joint `joint`'s onset in `cycles` (t_n = n·period), with |e| > `error_limit_deg` as diverged
/// and |u| ≥ `voltage_limit_v` − 1 mV as saturated. The first event is the first sustained
/// saturation or the divergence, whichever comes first; an oscillation counts when e, detrended
/// over the 2 s before it, crosses zero at least 4 times and grows by more than 1.3×.
DivergenceOnset divergence_onset(const std::vector<CycleRecord>& cycles, std::size_t joint,
                                 double error_limit_deg, double voltage_limit_v);

}  // namespace mrac::experiment
