#include "mrac/sim/arm.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace mrac::sim {
namespace {

constexpr double kMinStep_s = 1e-6;

bool valid_joint(int joint_index) noexcept {
  assert(joint_index >= 0 && joint_index < kJointCount);
  return joint_index >= 0 && joint_index < kJointCount;
}

double sign(double value) noexcept { return value > 0.0 ? 1.0 : (value < 0.0 ? -1.0 : 0.0); }

std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

std::uint64_t rotl(std::uint64_t x, int k) noexcept {
  return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
}

// xoshiro256** (Blackman and Vigna): the same sequence on every platform and compiler.
std::uint64_t next_u64(std::array<std::uint64_t, 4>& s) noexcept {
  const std::uint64_t result = rotl(s[1] * 5U, 7) * 9U;
  const std::uint64_t t = s[1] << 17U;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

// The spring's deflection beyond the free play.
double dead_zone(double value, double half_width) noexcept {
  if (value > half_width) {
    return value - half_width;
  }
  if (value < -half_width) {
    return value + half_width;
  }
  return 0.0;
}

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
    static_friction_nm_(j) = joint.static_friction_nm;
    stribeck_rad_s_(j) = rad_from_deg(joint.stribeck_velocity_deg_s);
    drive_time_constant_s_(j) = joint.drive_time_constant_s;
    drive_dead_time_s_(j) = joint.drive_dead_time_s;
    stiffness_nm_per_rad_(j) = joint.joint_stiffness_nm_per_rad;
    damping_nm_s_per_rad_(j) = joint.joint_damping_nm_s_per_rad;
    half_backlash_rad_(j) = 0.5 * rad_from_deg(joint.backlash_deg);
    rotor_inertia_kg_m2_(j) = joint.gear_ratio * joint.gear_ratio * joint.rotor_inertia_kg_m2;
    noise_deg_(j) = joint.position_noise_deg;
    compliant_[static_cast<std::size_t>(j)] =
        joint.joint_stiffness_nm_per_rad > 0.0 && rotor_inertia_kg_m2_(j) > 0.0;
    any_compliant_ = any_compliant_ || compliant_[static_cast<std::size_t>(j)];
    any_stiction_ = any_stiction_ || joint.static_friction_nm > 0.0;
    any_lag_ = any_lag_ || joint.drive_time_constant_s > 0.0;
    any_dead_time_ = any_dead_time_ || joint.drive_dead_time_s > 0.0;
    any_noise_ = any_noise_ || joint.position_noise_deg > 0.0;
  }
  data_.position_rad = data_.position_rad.cwiseMax(min_position_rad_).cwiseMin(max_position_rad_);
  data_.motor_position_rad = data_.position_rad;
  std::uint64_t seed = model_.seed;
  for (std::uint64_t& word : data_.rng) {
    word = splitmix64(seed);
  }
  if (any_noise_) {
    draw_noise();
  }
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
  data_.motor_position_rad = data_.position_rad;
  data_.motor_velocity_rad_s = qd_rad_s;
  for (int j = 0; j < kJointCount; ++j) {
    auto& brake = data_.brake[static_cast<std::size_t>(j)];
    data_.slip_direction(j) = 0.0;
    if (brake != BrakeState::kReleased) {
      brake = BrakeState::kReleased;
      set_brake(j, true);
    }
  }
}

JointVector Arm::motor_voltage_v() const noexcept {
  if (any_lag_ || any_dead_time_) {
    return data_.drive_voltage_v;
  }
  return model_.driver_gain_v_per_v * data_.command_v;
}

JointVector Arm::current_a() const noexcept {
  const JointVector& motor_velocity_rad_s =
      any_compliant_ ? data_.motor_velocity_rad_s : data_.velocity_rad_s;
  const JointVector emf_v = back_emf_v_s_per_rad_.cwiseProduct(motor_velocity_rad_s);
  const JointVector voltage_v = motor_voltage_v();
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
  const double position_deg =
      any_noise_ ? deg_from_rad(data_.position_rad(joint_index)) + data_.noise_deg(joint_index)
                 : deg_from_rad(data_.position_rad(joint_index));
  const double counts = std::round(position_deg / resolution_deg);
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::clamp(counts, kMin, kMax));
}

bool Arm::brake_holding(int joint_index) const noexcept {
  return valid_joint(joint_index) &&
         data_.brake[static_cast<std::size_t>(joint_index)] == BrakeState::kHolding;
}

// Joint friction: Coulomb smoothed by tanh plus viscous; with static friction, the Coulomb
// level rises to static_friction_nm at rest with a Gaussian Stribeck curve.
JointVector Arm::friction_nm(const JointVector& qd_rad_s) const noexcept {
  JointVector friction;
  for (int j = 0; j < kJointCount; ++j) {
    double level_nm = coulomb_nm_(j);
    if (any_stiction_ && static_friction_nm_(j) > 0.0) {
      const double ratio = qd_rad_s(j) / stribeck_rad_s_(j);
      level_nm += (static_friction_nm_(j) - coulomb_nm_(j)) * std::exp(-ratio * ratio);
    }
    friction(j) = level_nm * std::tanh(qd_rad_s(j) / smoothing_rad_s_(j)) +
                  viscous_nm_s_per_rad_(j) * qd_rad_s(j);
  }
  return friction;
}

// Voltage-mode motor with a current limit, seen at the joint through the gear, minus the
// joint friction. `qd_rad_s` is the gear output's speed (the link's on a rigid joint).
JointVector Arm::motor_torque_nm(const JointVector& qd_rad_s,
                                 const JointVector& voltage_v) const noexcept {
  const JointVector friction = friction_nm(qd_rad_s);
  JointVector torque_nm;
  for (int j = 0; j < kJointCount; ++j) {
    const double current_a =
        std::clamp((voltage_v(j) - back_emf_v_s_per_rad_(j) * qd_rad_s(j)) / resistance_ohm_(j),
                   -current_limit_a_(j), current_limit_a_(j));
    torque_nm(j) = torque_per_ampere_nm_(j) * current_a - friction(j);
  }
  return torque_nm;
}

// Holding brakes constrain their joints (q' = q'' = 0): the free joints obey the reduced system
// M_ff q''_f = tau_f - b_f, written in 4x4 form by replacing each held row and column with
// the identity. A slipping brake adds brake_torque_nm of friction against the motion.
// A compliant joint's link is driven by its spring and damper; its motor side (rotor inertia,
// motor torque, friction) is a separate body.
Arm::Acceleration Arm::accelerations(const JointVector& q_rad, const JointVector& qd_rad_s,
                                     const MotorState& motor) const noexcept {
  JointMatrix mass;
  JointVector bias;
  dynamics_.mass_matrix_and_bias(q_rad, qd_rad_s, mass, bias);
  Acceleration out;
  out.motor_acceleration_rad_s2.setZero();
  JointVector torque_nm;
  if (any_compliant_) {
    const JointVector motor_nm = motor_torque_nm(motor.velocity_rad_s, motor.voltage_v);
    const JointVector rigid_nm = motor_torque_nm(qd_rad_s, motor.voltage_v);
    for (int j = 0; j < kJointCount; ++j) {
      if (!compliant_[static_cast<std::size_t>(j)]) {
        torque_nm(j) = rigid_nm(j);
        continue;
      }
      const double deflection_rad =
          dead_zone(motor.position_rad(j) - q_rad(j), half_backlash_rad_(j));
      const bool in_contact = deflection_rad != 0.0 || half_backlash_rad_(j) == 0.0;
      const double spring_nm =
          in_contact ? stiffness_nm_per_rad_(j) * deflection_rad +
                           damping_nm_s_per_rad_(j) * (motor.velocity_rad_s(j) - qd_rad_s(j))
                     : 0.0;
      torque_nm(j) = spring_nm;
      mass(j, j) -= rotor_inertia_kg_m2_(j);
      out.motor_acceleration_rad_s2(j) = (motor_nm(j) - spring_nm) / rotor_inertia_kg_m2_(j);
    }
  } else {
    torque_nm = motor_torque_nm(qd_rad_s, motor.voltage_v);
  }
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
    const JointVector voltage_v = motor_voltage_v();
    const Acceleration now =
        accelerations(data_.position_rad, data_.velocity_rad_s,
                      {data_.motor_position_rad, data_.motor_velocity_rad_s, voltage_v});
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

JointVector Arm::delayed_command_v(double time_s) const noexcept {
  JointVector command_v;
  for (int j = 0; j < kJointCount; ++j) {
    // The newest command applied at least the dead time ago (the oldest kept, if none).
    const double applied_by_s = time_s - drive_dead_time_s_(j) + 1e-12;
    int index = data_.history_newest;
    for (int age = 0; age < kCommandHistory - 1; ++age) {
      if (data_.history[static_cast<std::size_t>(index)].time_s <= applied_by_s) {
        break;
      }
      index = (index + kCommandHistory - 1) % kCommandHistory;
    }
    command_v(j) = data_.history[static_cast<std::size_t>(index)].command_v(j);
  }
  return command_v;
}

void Arm::record_command() noexcept {
  const AppliedCommand& newest = data_.history[static_cast<std::size_t>(data_.history_newest)];
  if (newest.command_v == data_.command_v) {
    return;
  }
  data_.history_newest = (data_.history_newest + 1) % kCommandHistory;
  data_.history[static_cast<std::size_t>(data_.history_newest)] = {data_.time_s, data_.command_v};
}

// Box-Muller on xoshiro256**, both values of each pair used.
double Arm::next_normal() noexcept {
  if (data_.has_spare_normal) {
    data_.has_spare_normal = false;
    return data_.spare_normal;
  }
  constexpr double kUnit = 0x1.0p-53;
  const double u1 = (static_cast<double>(next_u64(data_.rng) >> 11U) + 1.0) * kUnit;  // (0, 1]
  const double u2 = static_cast<double>(next_u64(data_.rng) >> 11U) * kUnit;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  data_.spare_normal = radius * std::sin(angle);
  data_.has_spare_normal = true;
  return radius * std::cos(angle);
}

void Arm::draw_noise() noexcept {
  for (int j = 0; j < kJointCount; ++j) {
    data_.noise_deg(j) = noise_deg_(j) * next_normal();
  }
}

void Arm::step(double h_s) noexcept {
  // Drive voltages at the RK4 stage times 0, h/2 and h: the command (after the dead time) is
  // held over the step, so the lag's exact solution gives them.
  JointVector v_start = model_.driver_gain_v_per_v * data_.command_v;
  JointVector v_half = v_start;
  JointVector v_end = v_start;
  if (any_lag_ || any_dead_time_) {
    const JointVector target_v =
        model_.driver_gain_v_per_v *
        (any_dead_time_ ? delayed_command_v(data_.time_s) : JointVector(data_.command_v));
    v_start = target_v;
    v_half = target_v;
    v_end = target_v;
    for (int j = 0; j < kJointCount; ++j) {
      const double tau_s = drive_time_constant_s_(j);
      if (tau_s > 0.0) {
        const double offset_v = data_.drive_voltage_v(j) - target_v(j);
        v_start(j) = data_.drive_voltage_v(j);
        v_half(j) = target_v(j) + offset_v * std::exp(-0.5 * h_s / tau_s);
        v_end(j) = target_v(j) + offset_v * std::exp(-h_s / tau_s);
      }
    }
    data_.drive_voltage_v = v_end;
  }
  const JointVector& q = data_.position_rad;
  const JointVector& v = data_.velocity_rad_s;
  const JointVector& p = data_.motor_position_rad;
  const JointVector& w = data_.motor_velocity_rad_s;
  const Acceleration s1 = accelerations(q, v, {p, w, v_start});
  const JointVector& a1 = s1.acceleration_rad_s2;
  const JointVector q2 = q + 0.5 * h_s * v;
  const JointVector v2 = v + 0.5 * h_s * a1;
  const JointVector p2 = p + 0.5 * h_s * w;
  const JointVector w2 = w + 0.5 * h_s * s1.motor_acceleration_rad_s2;
  const Acceleration s2 = accelerations(q2, v2, {p2, w2, v_half});
  const JointVector& a2 = s2.acceleration_rad_s2;
  const JointVector q3 = q + 0.5 * h_s * v2;
  const JointVector v3 = v + 0.5 * h_s * a2;
  const JointVector p3 = p + 0.5 * h_s * w2;
  const JointVector w3 = w + 0.5 * h_s * s2.motor_acceleration_rad_s2;
  const Acceleration s3 = accelerations(q3, v3, {p3, w3, v_half});
  const JointVector& a3 = s3.acceleration_rad_s2;
  const JointVector q4 = q + h_s * v3;
  const JointVector v4 = v + h_s * a3;
  const JointVector p4 = p + h_s * w3;
  const JointVector w4 = w + h_s * s3.motor_acceleration_rad_s2;
  const Acceleration s4 = accelerations(q4, v4, {p4, w4, v_end});
  const JointVector& a4 = s4.acceleration_rad_s2;
  data_.position_rad += (h_s / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4);
  data_.velocity_rad_s += (h_s / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  if (any_compliant_) {
    data_.motor_position_rad += (h_s / 6.0) * (w + 2.0 * w2 + 2.0 * w3 + w4);
    data_.motor_velocity_rad_s +=
        (h_s / 6.0) * (s1.motor_acceleration_rad_s2 + 2.0 * s2.motor_acceleration_rad_s2 +
                       2.0 * s3.motor_acceleration_rad_s2 + s4.motor_acceleration_rad_s2);
    for (int j = 0; j < kJointCount; ++j) {
      if (!compliant_[static_cast<std::size_t>(j)]) {
        data_.motor_position_rad(j) = data_.position_rad(j);
        data_.motor_velocity_rad_s(j) = data_.velocity_rad_s(j);
      }
    }
  } else {
    data_.motor_position_rad = data_.position_rad;
    data_.motor_velocity_rad_s = data_.velocity_rad_s;
  }
  data_.time_s += h_s;
}

void Arm::advance(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return;
  }
  if (any_dead_time_) {
    record_command();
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
  if (any_noise_) {
    draw_noise();
  }
}

}  // namespace mrac::sim
