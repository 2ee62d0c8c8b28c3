#pragma once
/// The simulated plant: the arm's rigid-body dynamics driven by voltage-mode DC motors through
/// lossy gears, with joint friction, holding brakes, hard stops and quantising encoders; and,
/// each off unless its YAML key is set (docs/arm.md): position-sensor noise, the drive's lag
/// and dead time, joint compliance with backlash, and Stribeck static friction.
/// Allocation-free after construction.
#include <array>
#include <cstdint>

#include "mrac/sim/arm_dynamics.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::sim {

class Arm {
 public:
  /// Starts at rest at the model's initial positions, brakes released, commands zero.
  explicit Arm(const ArmModel& model);

  /// Drive input of one joint [V], clamped to +-command_limit_v and held until changed
  /// (zero-order hold). Non-finite input counts as 0 V. Positive drives the joint positive.
  /// Real-time: no allocation, locks or I/O.
  void set_command_v(int joint_index, double command_v) noexcept;
  /// Engages or releases one joint's holding brake.
  /// Real-time: no allocation, locks or I/O.
  void set_brake(int joint_index, bool engaged) noexcept;
  /// Point mass at the tool point [kg]; takes effect from the next step.
  /// Real-time: no allocation, locks or I/O.
  void set_payload_kg(double payload_kg) noexcept;
  /// Advances the simulation by dt_s with RK4 steps of at most max_step_s.
  /// Real-time: no allocation, locks or I/O.
  void advance(double dt_s) noexcept;
  /// Puts the arm at q_rad (clamped to the hard stops) moving at qd_rad_s; time, commands,
  /// brakes and payload are kept.
  void reset_to(const JointVector& q_rad,
                const JointVector& qd_rad_s = JointVector::Zero()) noexcept;

  /// Link positions and velocities.
  const JointVector& position_rad() const noexcept { return data_.position_rad; }
  const JointVector& velocity_rad_s() const noexcept { return data_.velocity_rad_s; }
  /// Gear-output (motor side) position, in joint units: equal to the link's on a rigid joint.
  const JointVector& motor_position_rad() const noexcept { return data_.motor_position_rad; }
  const JointVector& motor_velocity_rad_s() const noexcept { return data_.motor_velocity_rad_s; }
  /// The drives' output voltages [V] (after the lag and dead time, if any).
  JointVector motor_voltage_v() const noexcept;
  /// Motor currents at the present state and commands [A].
  JointVector current_a() const noexcept;
  /// Encoder reading of one joint: (link position + sensor noise) / resolution rounded to the
  /// nearest count. The noise sample is drawn once per advance() (and at construction).
  std::int32_t encoder_counts(int joint_index) const noexcept;
  /// True while an engaged brake holds its joint still (false while it slips or is released).
  bool brake_holding(int joint_index) const noexcept;
  double time_s() const noexcept { return data_.time_s; }
  double payload_kg() const noexcept { return dynamics_.payload_kg(); }
  const ArmModel& model() const noexcept { return model_; }
  const ArmDynamics& dynamics() const noexcept { return dynamics_; }

 private:
  enum class BrakeState : std::uint8_t { kReleased, kHolding, kSlipping };
  /// Commands as they were applied, for the drives' dead time.
  static constexpr int kCommandHistory = 128;
  struct AppliedCommand {
    double time_s = -1e300;
    JointVector command_v = JointVector::Zero();
  };

  /// Mutable state (Pinocchio's Data).
  struct Data {
    JointVector position_rad = JointVector::Zero();
    JointVector velocity_rad_s = JointVector::Zero();
    JointVector command_v = JointVector::Zero();
    std::array<BrakeState, kJointCount> brake{};
    /// Sign of the velocity while a brake slips; its friction opposes it.
    JointVector slip_direction = JointVector::Zero();
    double time_s = 0.0;
    /// Motor side of a compliant joint (joint units); tracks the link on a rigid one.
    JointVector motor_position_rad = JointVector::Zero();
    JointVector motor_velocity_rad_s = JointVector::Zero();
    /// The lagging drive's output voltage.
    JointVector drive_voltage_v = JointVector::Zero();
    JointVector noise_deg = JointVector::Zero();
    std::array<AppliedCommand, kCommandHistory> history{};
    int history_newest = 0;
    std::array<std::uint64_t, 4> rng{};
    double spare_normal = 0.0;
    bool has_spare_normal = false;
  };

  struct Acceleration {
    JointVector acceleration_rad_s2;
    /// Torque each holding brake must supply [N m] (zero for the others).
    JointVector holding_torque_nm;
    JointVector motor_acceleration_rad_s2;
  };
  /// One RK4 stage's state of the compliant joints' motor sides and the drive voltages.
  struct MotorState {
    const JointVector& position_rad;
    const JointVector& velocity_rad_s;
    const JointVector& voltage_v;
  };

  JointVector friction_nm(const JointVector& qd_rad_s) const noexcept;
  JointVector motor_torque_nm(const JointVector& qd_rad_s,
                              const JointVector& voltage_v) const noexcept;
  Acceleration accelerations(const JointVector& q_rad, const JointVector& qd_rad_s,
                             const MotorState& motor) const noexcept;
  void update_brakes_before_step() noexcept;
  void update_brakes_after_step() noexcept;
  void step(double h_s) noexcept;
  void apply_hard_stops() noexcept;
  /// The command the drive acts on at time_s (dead time applied).
  JointVector delayed_command_v(double time_s) const noexcept;
  void record_command() noexcept;
  void draw_noise() noexcept;
  double next_normal() noexcept;

  ArmModel model_;
  ArmDynamics dynamics_;
  JointVector back_emf_v_s_per_rad_;
  JointVector torque_per_ampere_nm_;
  JointVector current_limit_a_;
  JointVector resistance_ohm_;
  JointVector coulomb_nm_;
  JointVector viscous_nm_s_per_rad_;
  JointVector smoothing_rad_s_;
  JointVector brake_torque_nm_;
  JointVector min_position_rad_;
  JointVector max_position_rad_;
  JointVector static_friction_nm_;
  JointVector stribeck_rad_s_;
  JointVector drive_time_constant_s_;
  JointVector drive_dead_time_s_;
  JointVector stiffness_nm_per_rad_;
  JointVector damping_nm_s_per_rad_;
  JointVector half_backlash_rad_;
  JointVector rotor_inertia_kg_m2_;  ///< N^2 Jm, on the motor side of a compliant joint
  JointVector noise_deg_;
  std::array<bool, kJointCount> compliant_{};
  bool any_compliant_ = false;
  bool any_stiction_ = false;
  bool any_lag_ = false;
  bool any_dead_time_ = false;
  bool any_noise_ = false;
  Data data_;
};

}  // namespace mrac::sim
