#include "mrac/control/reference_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "check.hpp"

namespace mrac::control {

Result<void> validate(const ReferenceModelParams& params) {
  if (auto ok = detail::check_positive("natural_frequency_rad_s", params.natural_frequency_rad_s);
      !ok) {
    return ok;
  }
  return detail::check_positive("damping_ratio", params.damping_ratio);
}

double inverse_reference_input(const SetpointDeg& setpoint, double natural_frequency_rad_s,
                               double damping_ratio) noexcept {
  const double wn2 = natural_frequency_rad_s * natural_frequency_rad_s;
  return (setpoint.acceleration_deg_s2 +
          2.0 * damping_ratio * natural_frequency_rad_s * setpoint.velocity_deg_s +
          wn2 * setpoint.position_deg) /
         wn2;  // eq. (16)
}

Result<ReferenceModel> ReferenceModel::create(const ReferenceModelParams& params, double period_s) {
  if (auto ok = validate(params); !ok) {
    return prefix(ok.error(), "reference_model");
  }
  if (auto ok = detail::check_positive("period_s", period_s); !ok) {
    return std::unexpected(ok.error());
  }
  const double wn = params.natural_frequency_rad_s;
  // Augmented exponential: exp([Am bm 0; 0 0 1/T; 0 0 0]·T) = [Φ Γ0 Γ1; 0 1 1; 0 0 1], where Γ1
  // is the response to an input that ramps linearly from r(k−1) to r(k) over the period.
  Eigen::Matrix4d augmented = Eigen::Matrix4d::Zero();
  augmented(0, 1) = 1.0;
  augmented(1, 0) = -wn * wn;
  augmented(1, 1) = -2.0 * params.damping_ratio * wn;  // eq. (6)
  augmented(1, 2) = wn * wn;
  augmented(2, 3) = 1.0 / period_s;
  const Eigen::Matrix4d discrete = (augmented * period_s).exp();

  ReferenceModel model;
  model.params_ = params;
  model.transition_ = discrete.topLeftCorner<2, 2>();
  model.input_gain_ = discrete.block<2, 1>(0, 2);
  if (params.hold == InputHold::kFirstOrder) {
    model.ramp_gain_ = discrete.block<2, 1>(0, 3);
  }
  return model;
}

void ReferenceModel::reset(const Eigen::Vector2d& state, double reference_input) noexcept {
  state_ = state;
  previous_input_ = reference_input;
}

const Eigen::Vector2d& ReferenceModel::step(double reference_input) noexcept {
  state_ = transition_ * state_ + input_gain_ * previous_input_ +
           ramp_gain_ * (reference_input - previous_input_);
  previous_input_ = reference_input;
  return state_;
}

}  // namespace mrac::control
