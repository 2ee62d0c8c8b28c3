#pragma once
/// The second-order reference model of eq. (6) and its inverse, eq. (16).
#include <Eigen/Core>

#include "mrac/common/error.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

/// How the reference input r is held between two control periods.
enum class InputHold {
  kZeroOrder,   ///< r constant over the period (the paper's discretisation)
  kFirstOrder,  ///< r linear between samples: removes the half-period lag of the zero-order hold
};

struct ReferenceModelParams {
  double natural_frequency_rad_s = 0.0;  ///< ωn (paper: 16.5 rad/s)
  double damping_ratio = 0.0;            ///< ξ (paper: 0.9103)
  InputHold hold = InputHold::kZeroOrder;
};

Result<void> validate(const ReferenceModelParams& params);

/// eq. (16): r = (θ̈d + 2ξωn·θ̇d + ωn²·θd)/ωn² [deg]; the model's response to r is then θd.
/// Real-time: no allocation, locks or I/O.
double inverse_reference_input(const SetpointDeg& setpoint, double natural_frequency_rad_s,
                               double damping_ratio) noexcept;

/// ẋm = Am·xm + bm·r with xm = [θm, θ̇m] (deg, deg/s), Am = [0 1; −ωn² −2ξωn], bm = [0; ωn²],
/// discretised exactly at the control period with the matrix exponential (once, in create()).
class ReferenceModel {
 public:
  static Result<ReferenceModel> create(const ReferenceModelParams& params, double period_s);

  /// Sets xm and the last reference input, e.g. to the measured state on the first cycle.
  /// Real-time: no allocation, locks or I/O.
  void reset(const Eigen::Vector2d& state, double reference_input) noexcept;
  /// Advances xm by one period to the sample at which `reference_input` is r; returns xm.
  /// Real-time: no allocation, locks or I/O.
  const Eigen::Vector2d& step(double reference_input) noexcept;

  const Eigen::Vector2d& state() const noexcept { return state_; }
  /// Φ = exp(Am·T).
  const Eigen::Matrix2d& transition() const noexcept { return transition_; }
  /// Γ0 = ∫₀ᵀ exp(Am·τ)·bm dτ, the response to a held r.
  const Eigen::Vector2d& input_gain() const noexcept { return input_gain_; }
  const ReferenceModelParams& params() const noexcept { return params_; }

 private:
  ReferenceModel() = default;

  ReferenceModelParams params_{};
  Eigen::Matrix2d transition_ = Eigen::Matrix2d::Identity();
  Eigen::Vector2d input_gain_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d ramp_gain_ = Eigen::Vector2d::Zero();  // Γ1: response to r's slope (FOH only)
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  double previous_input_ = 0.0;
};

}  // namespace mrac::control
