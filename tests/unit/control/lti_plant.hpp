#pragma once
// A second-order LTI joint for the control-law tests: θ̈ = −a·θ̇ + K·u + d (deg, volts),
// discretised exactly with a zero-order hold on u and d over the control period.
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "mrac/control/types.hpp"

namespace mrac::control::testing {

enum class VelocitySignal {
  kPositionDifference,  ///< Δposition/period, as the drive reports it
  kExact,               ///< the true velocity at the sample
};

class LtiPlant {
 public:
  /// `encoder_resolution_deg` > 0 quantises the measured position to whole counts.
  LtiPlant(double gain_deg_s2_per_v, double damping_per_s, double period_s,
           double encoder_resolution_deg = 0.0,
           VelocitySignal velocity = VelocitySignal::kPositionDifference)
      : period_s_(period_s), resolution_deg_(encoder_resolution_deg), velocity_(velocity) {
    Eigen::Matrix3d augmented = Eigen::Matrix3d::Zero();
    augmented(0, 1) = 1.0;
    augmented(1, 1) = -damping_per_s;
    augmented(1, 2) = 1.0;  // input in deg/s²: K·u + d
    const Eigen::Matrix3d discrete = (augmented * period_s).exp();
    transition_ = discrete.topLeftCorner<2, 2>();
    input_gain_ = discrete.block<2, 1>(0, 2);
    gain_deg_s2_per_v_ = gain_deg_s2_per_v;
  }

  /// Applies u and d for one period.
  void advance(double voltage_v, double disturbance_deg_s2 = 0.0) {
    previous_measured_deg_ = measured_position_deg();
    state_ =
        transition_ * state_ + input_gain_ * (gain_deg_s2_per_v_ * voltage_v + disturbance_deg_s2);
    ++steps_;
  }

  /// Position in whole counts when quantised; velocity as chosen in the constructor.
  MeasurementDeg measure() const {
    const double position_deg = measured_position_deg();
    const bool exact = steps_ == 0 || velocity_ == VelocitySignal::kExact;
    const double velocity_deg_s =
        exact ? state_(1) : (position_deg - previous_measured_deg_) / period_s_;
    return {position_deg, velocity_deg_s};
  }

  void set_state(double position_deg, double velocity_deg_s) {
    state_ = {position_deg, velocity_deg_s};
    previous_measured_deg_ = measured_position_deg();
    steps_ = 0;
  }
  double position_deg() const { return state_(0); }
  double velocity_deg_s() const { return state_(1); }

 private:
  double measured_position_deg() const {
    if (resolution_deg_ <= 0.0) {
      return state_(0);
    }
    return std::round(state_(0) / resolution_deg_) * resolution_deg_;
  }

  double period_s_;
  double resolution_deg_;
  VelocitySignal velocity_;
  double gain_deg_s2_per_v_ = 0.0;
  Eigen::Matrix2d transition_;
  Eigen::Vector2d input_gain_;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();
  double previous_measured_deg_ = 0.0;
  long steps_ = 0;
};

/// θd = Σ amplitude·sin(2π·f·t) and its derivatives.
struct SineSum {
  struct Component {
    double amplitude_deg;
    double frequency_hz;
  };
  std::vector<Component> components;

  SetpointDeg at(double t_s) const {
    SetpointDeg setpoint{};
    for (const Component& component : components) {
      const double w = 2.0 * std::numbers::pi * component.frequency_hz;
      const double a = component.amplitude_deg;
      setpoint.position_deg += a * std::sin(w * t_s);
      setpoint.velocity_deg_s += a * w * std::cos(w * t_s);
      setpoint.acceleration_deg_s2 += -a * w * w * std::sin(w * t_s);
    }
    return setpoint;
  }
};

}  // namespace mrac::control::testing
