#include "mrac/ident/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mrac::ident {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool fraction(double v) { return std::isfinite(v) && v > 0.0 && v < 1.0; }

}  // namespace

Result<void> validate(const ExcitationParams& p) {
  const auto bad = [](const char* name, double v, const char* range) {
    return fail(std::string(name) + ": " + std::to_string(v) + " must be " + range);
  };
  if (!positive(p.bounds.voltage_limit_v)) {
    return bad("voltage_limit_v", p.bounds.voltage_limit_v, "finite and > 0");
  }
  if (!positive(p.bounds.position_window_deg)) {
    return bad("position_window_deg", p.bounds.position_window_deg, "finite and > 0");
  }
  if (!positive(p.bounds.max_velocity_deg_s)) {
    return bad("max_velocity_deg_s", p.bounds.max_velocity_deg_s, "finite and > 0");
  }
  if (!(std::isfinite(p.start_s) && p.start_s >= 0.0)) {
    return bad("start_s", p.start_s, "finite and >= 0");
  }
  if (!positive(p.duration_s)) {
    return bad("duration_s", p.duration_s, "finite and > 0");
  }
  if (!positive(p.min_hold_s) || !(std::isfinite(p.max_hold_s) && p.max_hold_s >= p.min_hold_s)) {
    return fail("min_hold_s, max_hold_s: need 0 < min_hold_s <= max_hold_s, got " +
                std::to_string(p.min_hold_s) + ", " + std::to_string(p.max_hold_s));
  }
  if (!(std::isfinite(p.centering_gain_v_per_deg) && p.centering_gain_v_per_deg >= 0.0)) {
    return bad("centering_gain_v_per_deg", p.centering_gain_v_per_deg, "finite and >= 0");
  }
  if (!fraction(p.centering_fraction) || !fraction(p.hold_fraction) ||
      !fraction(p.initial_amplitude_fraction) || !fraction(p.grow_below) ||
      !fraction(p.shrink_above) || p.grow_below >= p.shrink_above) {
    return fail(
        "centering_fraction, hold_fraction, initial_amplitude_fraction, grow_below, shrink_above: "
        "each must be "
        "in (0, 1), grow_below < shrink_above");
  }
  if (!positive(p.segment_s)) {
    return bad("segment_s", p.segment_s, "finite and > 0");
  }
  if (!(std::isfinite(p.prediction_s) && p.prediction_s >= 0.0)) {
    return bad("prediction_s", p.prediction_s, "finite and >= 0");
  }
  if (!(std::isfinite(p.velocity_filter_s) && p.velocity_filter_s >= 0.0)) {
    return bad("velocity_filter_s", p.velocity_filter_s, "finite and >= 0");
  }
  return {};
}

const char* to_string(ExcitationStatus status) noexcept {
  switch (status) {
    case ExcitationStatus::kHolding:
      return "holding";
    case ExcitationStatus::kExciting:
      return "exciting";
    case ExcitationStatus::kWindowWouldBeCrossed:
      return "the position window would be crossed";
    case ExcitationStatus::kVelocityLimitCrossed:
      return "the velocity limit was crossed";
  }
  return "unknown";
}

ExcitationGenerator::ExcitationGenerator(const ExcitationParams& params) noexcept
    : params_(params),
      centering_gain_v_per_deg_(params.centering_gain_v_per_deg > 0.0
                                    ? params.centering_gain_v_per_deg
                                    : params.centering_fraction * params.bounds.voltage_limit_v /
                                          params.bounds.position_window_deg),
      hold_gain_v_per_deg_(params.hold_fraction * params.bounds.voltage_limit_v /
                           params.bounds.position_window_deg),
      amplitude_v_(params.initial_amplitude_fraction * params.bounds.voltage_limit_v),
      rng_(params.seed) {}

double ExcitationGenerator::uniform() noexcept {
  return static_cast<double>(splitmix64(rng_) >> 11U) * 0x1.0p-53;
}

void ExcitationGenerator::adapt_amplitude() noexcept {
  const ExcitationBounds& b = params_.bounds;
  const double excursion = segment_peak_excursion_deg_ / b.position_window_deg;
  const double velocity = segment_peak_velocity_deg_s_ / b.max_velocity_deg_s;
  const double worst = std::max({excursion, velocity, segment_peak_neighbour_use_});
  // Leave the feedback room within the budget.
  const double max_amplitude_v = (1.0 - params_.centering_fraction) * b.voltage_limit_v;
  if (worst > params_.shrink_above) {
    amplitude_v_ *= 0.7;
  } else if (worst < params_.grow_below) {
    amplitude_v_ = std::min(amplitude_v_ * 1.3, max_amplitude_v);
  }
  segment_peak_excursion_deg_ = 0.0;
  segment_peak_velocity_deg_s_ = 0.0;
  segment_peak_neighbour_use_ = 0.0;
}

ExcitationOutput ExcitationGenerator::step(double time_s, double position_deg,
                                           double neighbour_bound_use) noexcept {
  if (!started_) {
    started_ = true;
    summary_.start_position_deg = position_deg;
    previous_position_deg_ = position_deg;
    previous_time_s_ = time_s;
    next_switch_s_ = params_.start_s;
    segment_end_s_ = params_.start_s + params_.segment_s;
  }
  const double dt_s = time_s - previous_time_s_;
  if (dt_s > 0.0) {
    const double raw_deg_s = (position_deg - previous_position_deg_) / dt_s;
    const double smoothing =
        params_.velocity_filter_s > 0.0 ? 1.0 - std::exp(-dt_s / params_.velocity_filter_s) : 1.0;
    velocity_deg_s_ += smoothing * (raw_deg_s - velocity_deg_s_);
  }
  const double velocity_deg_s = velocity_deg_s_;
  previous_position_deg_ = position_deg;
  previous_time_s_ = time_s;

  const double excursion_deg = position_deg - summary_.start_position_deg;
  summary_.peak_excursion_deg = std::max(summary_.peak_excursion_deg, std::abs(excursion_deg));
  summary_.peak_velocity_deg_s = std::max(summary_.peak_velocity_deg_s, std::abs(velocity_deg_s));
  segment_peak_excursion_deg_ = std::max(segment_peak_excursion_deg_, std::abs(excursion_deg));
  segment_peak_velocity_deg_s_ = std::max(segment_peak_velocity_deg_s_, std::abs(velocity_deg_s));
  segment_peak_neighbour_use_ = std::max(segment_peak_neighbour_use_, neighbour_bound_use);

  const ExcitationBounds& b = params_.bounds;
  bound_use_ = std::max(std::abs(excursion_deg) / b.position_window_deg,
                        std::abs(velocity_deg_s) / b.max_velocity_deg_s);
  if (std::abs(velocity_deg_s) > b.max_velocity_deg_s) {
    return {0.0, ExcitationStatus::kVelocityLimitCrossed};
  }
  if (std::abs(excursion_deg + velocity_deg_s * params_.prediction_s) > b.position_window_deg) {
    return {0.0, ExcitationStatus::kWindowWouldBeCrossed};
  }

  const bool exciting = time_s >= params_.start_s && !finished(time_s);
  if (exciting) {
    bound_use_ = 0.0;  // a neighbour excited at the same time does not back off for this one
  }
  // After the excitation the pull firms up over a second: a step to the hold gain at a few
  // degrees out would kick a fast joint past its velocity limit.
  constexpr double kHoldRamp_s = 1.0;
  const double since_end_s = time_s - (params_.start_s + params_.duration_s);
  const double hold_weight =
      exciting ? 0.0 : (since_end_s < 0.0 ? 1.0 : std::min(1.0, since_end_s / kHoldRamp_s));
  const double feedback_v = -(centering_gain_v_per_deg_ +
                              hold_weight * (hold_gain_v_per_deg_ - centering_gain_v_per_deg_)) *
                            excursion_deg;
  double excitation_v = 0.0;
  if (exciting) {
    if (time_s >= segment_end_s_) {
      adapt_amplitude();
      segment_end_s_ += params_.segment_s;
    }
    if (time_s >= next_switch_s_) {
      // A random level, pushed back towards the start pose once a third of the window is used.
      const double third = b.position_window_deg / 3.0;
      if (excursion_deg > third) {
        level_ = -1.0;
      } else if (excursion_deg < -third) {
        level_ = 1.0;
      } else {
        level_ = uniform() < 0.5 ? -1.0 : 1.0;
      }
      next_switch_s_ =
          time_s + params_.min_hold_s + uniform() * (params_.max_hold_s - params_.min_hold_s);
    }
    excitation_v = level_ * amplitude_v_;
    summary_.final_amplitude_v = amplitude_v_;
  }
  const double voltage_v =
      std::clamp(feedback_v + excitation_v, -b.voltage_limit_v, b.voltage_limit_v);
  summary_.peak_voltage_v = std::max(summary_.peak_voltage_v, std::abs(voltage_v));
  return {voltage_v, exciting ? ExcitationStatus::kExciting : ExcitationStatus::kHolding};
}

}  // namespace mrac::ident
