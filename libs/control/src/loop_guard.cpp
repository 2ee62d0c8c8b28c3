#include "mrac/control/loop_guard.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace mrac::control {

Result<void> validate(const LoopGuardParams& params) {
  if (auto ok = detail::check_positive("loop_guard_error_deg", params.trip_error_deg); !ok) {
    return ok;
  }
  if (auto ok = detail::check_positive("loop_guard_blend_s", params.blend_s); !ok) {
    return ok;
  }
  if (auto ok = detail::check_non_negative("loop_guard_budget_deg_s", params.trip_budget_deg_s);
      !ok) {
    return ok;
  }
  return validate(params.fallback);
}

Result<LoopGuard> LoopGuard::create(const LoopGuardParams& params, double period_s) {
  if (auto ok = detail::check_non_negative("loop_guard_error_deg", params.trip_error_deg); !ok) {
    return std::unexpected(ok.error());
  }
  // Off: a fallback that validates, never applied.
  const PidParams fallback = params.trip_error_deg > 0.0 ? params.fallback : PidParams{};
  if (params.trip_error_deg > 0.0) {
    if (auto ok = validate(params); !ok) {
      return std::unexpected(ok.error());
    }
  }
  auto pid = Pid::create(fallback, period_s);
  if (!pid) {
    return std::unexpected(pid.error());
  }
  return LoopGuard(params, *pid);
}

double LoopGuard::step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                       double model_error_deg, double adaptive_v, double dt_s) noexcept {
  if (!on()) {
    return adaptive_v;
  }
  const double fallback_v = fallback_.step(measurement, setpoint, dt_s).voltage_v;
  const double excess_deg = std::abs(model_error_deg) - params_.trip_error_deg;
  if (!(excess_deg <= 0.0)) {  // NaN trips too
    excess_deg_s_ += std::isfinite(excess_deg) ? excess_deg * dt_s : INFINITY;
    tripped_ = tripped_ || !(excess_deg_s_ <= params_.trip_budget_deg_s);
  } else {
    excess_deg_s_ = std::max(0.0, excess_deg_s_ + excess_deg * dt_s);
  }
  if (tripped_) {
    weight_ = std::min(1.0, weight_ + dt_s / params_.blend_s);
  }
  return (1.0 - weight_) * adaptive_v + weight_ * fallback_v;
}

void LoopGuard::reset() noexcept {
  fallback_.reset();
  weight_ = 0.0;
  excess_deg_s_ = 0.0;
  tripped_ = false;
}

}  // namespace mrac::control
