#pragma once
/// The simulated plant: the arm's rigid-body dynamics driven by voltage-mode DC motors through
/// lossy gears, with joint friction, holding brakes, hard stops and quantising encoders.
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

  const JointVector& position_rad() const noexcept { return data_.position_rad; }
  const JointVector& velocity_rad_s() const noexcept { return data_.velocity_rad_s; }
  /// Motor currents at the present state and commands [A].
  JointVector current_a() const noexcept;
  /// Encoder reading of one joint: position / resolution rounded to the nearest count.
  std::int32_t encoder_counts(int joint_index) const noexcept;
  /// True while an engaged brake holds its joint still (false while it slips or is released).
  bool brake_holding(int joint_index) const noexcept;
  double time_s() const noexcept { return data_.time_s; }
  double payload_kg() const noexcept { return dynamics_.payload_kg(); }
  const ArmModel& model() const noexcept { return model_; }
  const ArmDynamics& dynamics() const noexcept { return dynamics_; }

 private:
  enum class BrakeState : std::uint8_t { kReleased, kHolding, kSlipping };

  /// Mutable state (Pinocchio's Data).
  struct Data {
    JointVector position_rad = JointVector::Zero();
    JointVector velocity_rad_s = JointVector::Zero();
    JointVector command_v = JointVector::Zero();
    std::array<BrakeState, kJointCount> brake{};
    /// Sign of the velocity while a brake slips; its friction opposes it.
    JointVector slip_direction = JointVector::Zero();
    double time_s = 0.0;
  };

  struct Acceleration {
    JointVector acceleration_rad_s2;
    /// Torque each holding brake must supply [N m] (zero for the others).
    JointVector holding_torque_nm;
  };

  JointVector motor_torque_nm(const JointVector& qd_rad_s) const noexcept;
  Acceleration accelerations(const JointVector& q_rad, const JointVector& qd_rad_s) const noexcept;
  void update_brakes_before_step() noexcept;
  void update_brakes_after_step() noexcept;
  void step(double h_s) noexcept;
  void apply_hard_stops() noexcept;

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
  Data data_;
};

}  // namespace mrac::sim
