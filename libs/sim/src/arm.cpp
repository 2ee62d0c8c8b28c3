#include "mrac/sim/arm.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace mrac::sim {
namespace {

constexpr double kMinStep_s = 1e-6;

bool valid_joint(int joint_index) noexcept {
  assert(joint_index >= 0 && joint_index < kJointCount);
  return joint_index >= 0 && joint_index < kJointCount;
}

double sign(double value) noexcept { return value > 0.0 ? 1.0 : (value < 0.0 ? -1.0 : 0.0); }

}  // namespace

Arm::Arm(const ArmModel& model) : model_(model), dynamics_(model, model.payload_kg) {
  for (int j = 0; j < kJointCount; ++j) {
    const JointParameters& joint = model_.joints[static_cast<std::size_t>(j)];
    back_emf_v_s_per_rad_(j) = joint.torque_constant_nm_per_a * joint.gear_ratio;
    torque_per_ampere_nm_(j) =
        model_.gear_efficiency * joint.gear_ratio * joint.torque_constant_nm_per_a;
    current_limit_a_(j) = joint.current_limit_a;
    resistance_ohm_(j) = joint.resistance_ohm;
    coulomb_nm_(j) = joint.coulomb_friction_nm;
    viscous_nm_s_per_rad_(j) = joint.viscous_friction_nm_s_per_rad;
    smoothing_rad_s_(j) = rad_from_deg(joint.friction_smoothing_deg_s);
    brake_torque_nm_(j) = joint.brake_torque_nm;
    min_position_rad_(j) = rad_from_deg(joint.min_position_deg);
    max_position_rad_(j) = rad_from_deg(joint.max_position_deg);
    data_.position_rad(j) = rad_from_deg(joint.initial_position_deg);
    data_.brake[static_cast<std::size_t>(j)] = BrakeState::kReleased;
  }
  data_.position_rad = data_.position_rad.cwiseMax(min_position_rad_).cwiseMin(max_position_rad_);
}

void Arm::set_command_v(int joint_index, double command_v) noexcept {
  if (!valid_joint(joint_index)) {
    return;
  }
  const double held_v = std::isfinite(command_v) ? command_v : 0.0;
  data_.command_v(joint_index) =
      std::clamp(held_v, -model_.command_limit_v, model_.command_limit_v);
}

void Arm::set_brake(int joint_index, bool engaged) noexcept {
  if (!valid_joint(joint_index)) {
    return;
  }
  auto& brake = data_.brake[static_cast<std::size_t>(joint_index)];
  if (!engaged) {
    brake = BrakeState::kReleased;
    data_.slip_direction(joint_index) = 0.0;
    return;
  }
  if (brake != BrakeState::kReleased) {
    return;
  }
  const double velocity_rad_s = data_.velocity_rad_s(joint_index);
  if (velocity_rad_s == 0.0) {
    brake = BrakeState::kHolding;
  } else {
    brake = BrakeState::kSlipping;
    data_.slip_direction(joint_index) = sign(velocity_rad_s);
  }
}

void Arm::set_payload_kg(double payload_kg) noexcept {
  if (!std::isfinite(payload_kg)) {
    return;
  }
  dynamics_ = ArmDynamics(model_, std::max(payload_kg, 0.0));
}

void Arm::reset_to(const JointVector& q_rad, const JointVector& qd_rad_s) noexcept {
  data_.position_rad = q_rad.cwiseMax(min_position_rad_).cwiseMin(max_position_rad_);
  data_.velocity_rad_s = qd_rad_s;
  for (int j = 0; j < kJointCount; ++j) {
    auto& brake = data_.brake[static_cast<std::size_t>(j)];
    data_.slip_direction(j) = 0.0;
    if (brake != BrakeState::kReleased) {
      brake = BrakeState::kReleased;
      set_brake(j, true);
    }
  }
}

JointVector Arm::current_a() const noexcept {
  const JointVector emf_v = back_emf_v_s_per_rad_.cwiseProduct(data_.velocity_rad_s);
  const JointVector voltage_v = model_.driver_gain_v_per_v * data_.command_v;
  return (voltage_v - emf_v)
      .cwiseQuotient(resistance_ohm_)
      .cwiseMax(-current_limit_a_)
      .cwiseMin(current_limit_a_);
}

std::int32_t Arm::encoder_counts(int joint_index) const noexcept {
  if (!valid_joint(joint_index)) {
    return 0;
  }
  const double resolution_deg =
      model_.joints[static_cast<std::size_t>(joint_index)].encoder_resolution_deg;
  const double counts = std::round(deg_from_rad(data_.position_rad(joint_index)) / resolution_deg);
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::clamp(counts, kMin, kMax));
}

bool Arm::brake_holding(int joint_index) const noexcept {
  return valid_joint(joint_index) &&
         data_.brake[static_cast<std::size_t>(joint_index)] == BrakeState::kHolding;
}

// Voltage-mode motor with a current limit, seen at the joint through the gear, minus the
// joint-side friction (Coulomb smoothed by tanh, plus viscous).
JointVector Arm::motor_torque_nm(const JointVector& qd_rad_s) const noexcept {
  JointVector torque_nm;
  for (int j = 0; j < kJointCount; ++j) {
    const double voltage_v = model_.driver_gain_v_per_v * data_.command_v(j);
    const double current_a =
        std::clamp((voltage_v - back_emf_v_s_per_rad_(j) * qd_rad_s(j)) / resistance_ohm_(j),
                   -current_limit_a_(j), current_limit_a_(j));
    const double friction_nm = coulomb_nm_(j) * std::tanh(qd_rad_s(j) / smoothing_rad_s_(j)) +
                               viscous_nm_s_per_rad_(j) * qd_rad_s(j);
    torque_nm(j) = torque_per_ampere_nm_(j) * current_a - friction_nm;
  }
  return torque_nm;
}

// Holding brakes constrain their joints (q' = q'' = 0): the free joints obey the reduced system
// M_ff q''_f = tau_f - b_f, written in 4x4 form by replacing each held row and column with
// the identity. A slipping brake adds brake_torque_nm of friction against the motion.
Arm::Acceleration Arm::accelerations(const JointVector& q_rad,
                                     const JointVector& qd_rad_s) const noexcept {
  JointMatrix mass;
  JointVector bias;
  dynamics_.mass_matrix_and_bias(q_rad, qd_rad_s, mass, bias);
  JointVector torque_nm = motor_torque_nm(qd_rad_s);
  JointMatrix reduced = mass;
  JointVector rhs = torque_nm - bias;
  for (int j = 0; j < kJointCount; ++j) {
    const BrakeState brake = data_.brake[static_cast<std::size_t>(j)];
    if (brake == BrakeState::kSlipping) {
      torque_nm(j) -= brake_torque_nm_(j) * data_.slip_direction(j);
      rhs(j) = torque_nm(j) - bias(j);
    } else if (brake == BrakeState::kHolding) {
      reduced.row(j).setZero();
      reduced.col(j).setZero();
      reduced(j, j) = 1.0;
      rhs(j) = 0.0;
    }
  }
  Acceleration out;
  out.acceleration_rad_s2 = reduced.llt().solve(rhs);
  out.holding_torque_nm.setZero();
  for (int j = 0; j < kJointCount; ++j) {
    if (data_.brake[static_cast<std::size_t>(j)] == BrakeState::kHolding) {
      out.holding_torque_nm(j) = mass.row(j).dot(out.acceleration_rad_s2) + bias(j) - torque_nm(j);
    }
  }
  return out;
}

// Stick-slip events are resolved at step boundaries: a holding brake whose required torque
// exceeds its rating starts to slip; a slipping brake holds again once the velocity reverses.
void Arm::update_brakes_before_step() noexcept {
  for (int j = 0; j < kJointCount; ++j) {
    if (data_.brake[static_cast<std::size_t>(j)] == BrakeState::kSlipping &&
        data_.velocity_rad_s(j) != 0.0) {
      data_.slip_direction(j) = sign(data_.velocity_rad_s(j));
    }
  }
  const bool any_holding = std::any_of(data_.brake.begin(), data_.brake.end(),
                                       [](BrakeState b) { return b == BrakeState::kHolding; });
  if (!any_holding) {
    return;
  }
  // Releasing one joint changes what the others must hold, so repeat until consistent.
  for (int pass = 0; pass < kJointCount; ++pass) {
    const Acceleration now = accelerations(data_.position_rad, data_.velocity_rad_s);
    bool changed = false;
    for (int j = 0; j < kJointCount; ++j) {
      auto& brake = data_.brake[static_cast<std::size_t>(j)];
      if (brake == BrakeState::kHolding &&
          std::abs(now.holding_torque_nm(j)) > brake_torque_nm_(j)) {
        brake = BrakeState::kSlipping;
        data_.slip_direction(j) = -sign(now.holding_torque_nm(j));
        changed = true;
      }
    }
    if (!changed) {
      return;
    }
  }
}

void Arm::update_brakes_after_step() noexcept {
  for (int j = 0; j < kJointCount; ++j) {
    auto& brake = data_.brake[static_cast<std::size_t>(j)];
    if (brake == BrakeState::kSlipping &&
        data_.velocity_rad_s(j) * data_.slip_direction(j) <= 0.0) {
      brake = BrakeState::kHolding;
      data_.velocity_rad_s(j) = 0.0;
      data_.slip_direction(j) = 0.0;
    }
  }
}

// Inelastic hard stops at the position limits.
void Arm::apply_hard_stops() noexcept {
  for (int j = 0; j < kJointCount; ++j) {
    if (data_.position_rad(j) < min_position_rad_(j)) {
      data_.position_rad(j) = min_position_rad_(j);
      data_.velocity_rad_s(j) = std::max(data_.velocity_rad_s(j), 0.0);
    } else if (data_.position_rad(j) > max_position_rad_(j)) {
      data_.position_rad(j) = max_position_rad_(j);
      data_.velocity_rad_s(j) = std::min(data_.velocity_rad_s(j), 0.0);
    }
  }
}

void Arm::step(double h_s) noexcept {
  const JointVector& q = data_.position_rad;
  const JointVector& v = data_.velocity_rad_s;
  const JointVector a1 = accelerations(q, v).acceleration_rad_s2;
  const JointVector q2 = q + 0.5 * h_s * v;
  const JointVector v2 = v + 0.5 * h_s * a1;
  const JointVector a2 = accelerations(q2, v2).acceleration_rad_s2;
  const JointVector q3 = q + 0.5 * h_s * v2;
  const JointVector v3 = v + 0.5 * h_s * a2;
  const JointVector a3 = accelerations(q3, v3).acceleration_rad_s2;
  const JointVector q4 = q + h_s * v3;
  const JointVector v4 = v + h_s * a3;
  const JointVector a4 = accelerations(q4, v4).acceleration_rad_s2;
  data_.position_rad += (h_s / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4);
  data_.velocity_rad_s += (h_s / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  data_.time_s += h_s;
}

void Arm::advance(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return;
  }
  const double max_step_s = std::max(model_.max_step_s, kMinStep_s);
  const double steps = std::max(1.0, std::ceil(dt_s / max_step_s - 1e-9));
  const double h_s = dt_s / steps;
  for (int i = 0; i < static_cast<int>(steps); ++i) {
    update_brakes_before_step();
    step(h_s);
    apply_hard_stops();
    update_brakes_after_step();
  }
}

}  // namespace mrac::sim
