#pragma once
/// One joint's commissioning: the bounded excitation and the record of what it did, then the
/// model fitted to that record. The same class runs in process (libs/experiment
/// commission_in_process()) and live over DDS (services/commission): the caller calls step()
/// once per control cycle with the cycle's time and measured position, applies the returned
/// command, and stops with 0 V on an abort status.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/ident/excitation.hpp"
#include "mrac/ident/joint_estimator.hpp"

namespace mrac::ident {

struct JointCommissioningParams {
  ExcitationParams excitation;
  EstimatorParams estimator;  ///< its period_s is the control period of step()
};

/// The identified model of one joint and how it was excited.
struct JointModel {
  int joint_id = 0;  ///< 1-4
  JointModelEstimate model;
  ExcitationSummary excitation;
  ExcitationParams excitation_params;
};

class JointCommissioner {
 public:
  /// Validates `params` and allocates the record (the excitation's duration at the period).
  static Result<JointCommissioner> create(int joint_id, const JointCommissioningParams& params);

  /// One control cycle: the command to apply [V] (whole millivolts, within the budget) and the
  /// status; while exciting, the position, the command and the other joints' positions (at
  /// most kMaxCoupledJoints, the same joints every cycle; for the inertial coupling) are
  /// recorded. `neighbour_bound_use`: the largest bound_use() of the other joints
  /// (ExcitationGenerator::step()). Real-time: no allocation, locks or I/O.
  ExcitationOutput step(double time_s, double position_deg,
                        std::span<const double> other_positions_deg = {},
                        double neighbour_bound_use = 0.0) noexcept;
  /// The voltage the drive actually applied over the period after the last step() (live: the
  /// next JointState's applied_voltage_v, which differs from the command when the gateway
  /// substituted a late one). Replaces that step's recorded command, so that the fit sees the
  /// plant's real input; no effect when the last step() recorded nothing. The caller calls it
  /// only for the cycle right after that step (no seq gap in between).
  /// Real-time: no allocation, locks or I/O.
  void correct_last_voltage(double applied_voltage_v) noexcept {
    if (last_step_recorded_) {
      voltage_v_.back() = applied_voltage_v;
    }
  }
  /// ExcitationGenerator::bound_use(). Real-time: no allocation, locks or I/O.
  double bound_use() const noexcept { return generator_.bound_use(); }
  /// True once the excitation window is over.
  bool finished(double time_s) const noexcept { return generator_.finished(time_s); }
  /// Fits the model to the record (set-up code: allocates). Errors name the joint.
  Result<JointModel> estimate() const;
  int joint_id() const noexcept { return joint_id_; }
  std::size_t recorded() const noexcept { return position_deg_.size(); }

 private:
  JointCommissioner(int joint_id, const JointCommissioningParams& params);

  int joint_id_;
  JointCommissioningParams params_;
  ExcitationGenerator generator_;
  std::vector<double> position_deg_;
  std::vector<double> voltage_v_;
  std::array<std::vector<double>, kMaxCoupledJoints> other_positions_deg_;
  std::size_t other_count_ = 0;
  bool last_step_recorded_ = false;
};

/// The outcome of one cycle of step_joints().
struct JointsCycle {
  int aborted = -1;  ///< index of the joint that aborted, -1 for none
  ExcitationStatus status = ExcitationStatus::kHolding;  ///< the aborted joint's status
};

/// One control cycle of an arm's commissioners (at most kMaxCoupledJoints + 1): each joint
/// gets the others' positions (its inertial coupling) and the largest bound use among them (so
/// that its excitation also backs off when it shakes a neighbour). `position_deg[i]` is joint
/// i's measured position, `voltage_v[i]` receives its command: 0 V for every joint once one
/// aborts. Shared by the in-process and the live commissioning.
/// Real-time: no allocation, locks or I/O.
JointsCycle step_joints(std::span<JointCommissioner> joints, double time_s,
                        std::span<const double> position_deg, std::span<double> voltage_v) noexcept;

}  // namespace mrac::ident
