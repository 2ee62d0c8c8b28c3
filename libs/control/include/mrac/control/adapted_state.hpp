#pragma once
/// What a warm start carries over from one run of an adaptive law to the next: the slowly
/// learned part of its state. The fast part (reference model, filters, back-off detector)
/// restarts from the measurement, as after reset().
#include "mrac/common/error.hpp"
#include "mrac/control/adaptive_gains.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

struct AdaptedState {
  AdaptiveGains gains;                       ///< k̂1, k̂2, φ̂ of eq. (9)
  double disturbance_estimate_deg_s2 = 0.0;  ///< the observer's d̂ (mrac_dr; 0 for mrac)
  /// The nominal model the gains were adapted against (as configured or commissioned).
  NominalJointModel model;
};

/// A gain farther than this × the largest ideal gain of the nominal model from zero is
/// refused when the law has no projection box (docs/operations.md, warm start).
inline constexpr double kWarmStartGainFactor = 10.0;

}  // namespace mrac::control
