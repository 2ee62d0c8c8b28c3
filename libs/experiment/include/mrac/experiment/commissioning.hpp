#pragma once
/// Commissioning of the simulated arm in one process (docs/commissioning.md): each
/// joint is excited within its bounds by ident::JointCommissioner, one cycle of the arm at a
/// time by ident::step_joints() (the same code that mrac-commission runs live over DDS), on a
/// sim::Arm sampled and quantised like the wire (whole encoder counts, whole-millivolt
/// commands), and its model is fitted.
///
/// How to call it (e.g. once per random arm of a Monte-Carlo):
///   sim::ArmModel arm = ...;                      // config::load_arm_model_file() or random
///   experiment::CommissioningSpec spec;           // defaults: ±2 V, ±10°, 60°/s, 20 s per
///                                                 // joint, one after the other, seed 1
///   spec.seed = plant_seed;                       // the excitation's random sequence
///   Result<experiment::ArmModels> models = experiment::commission_in_process(arm, spec);
///   if (!models) { /* models.error().message says which joint and why */ }
///   JointLawParams laws = experiment::with_commissioned_nominal(base_laws, *models);
///   // (*models)[j].model.gain_deg_s2_per_v.value / .standard_error, damping_per_s, ...
/// The arm's own sensor-noise seed is arm.seed. Pure: no files, clocks or logging; the default
/// run (82 s simulated) takes about 0.3 s. Accuracy and failure rates, also on random arms
/// (where a caller should expect errors and fall back to a datasheet model):
/// docs/commissioning.md.
#include <array>
#include <cstdint>

#include "mrac/common/error.hpp"
#include "mrac/experiment/run_loop.hpp"
#include "mrac/ident/joint_commissioner.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

/// The voltage-loop time constants [s] of the calibrated arm's drives (joints 1-4) as their
/// datasheets state them, rounded as a datasheet does (deploy/robots/arm4.yaml's simulated
/// drives have 2.24, 8.03, 15.3 and 1.28 ms). Another arm's drives have their own values
/// (mrac-commission --drive-lag-s).
inline constexpr std::array<double, kJointCount> kDatasheetDriveLag_s{0.002, 0.008, 0.015, 0.001};

struct CommissioningSpec {
  ident::ExcitationBounds bounds;  ///< the same for every joint
  double control_period_s = 0.01;
  double excitation_s = 20.0;  ///< per joint
  /// true: one joint at a time, the others held at their start pose (the better fit on the
  /// calibrated arm4.yaml); false: every joint at once, each with its own random sequence
  /// (with estimator.estimate_initial_positions, within 13% of K and a on every joint of the
  /// rigid arm4_ideal.yaml). docs/commissioning.md has the numbers.
  bool sequential = true;
  double settle_s = 0.5;  ///< hold before the first and after the last excitation
  std::uint64_t seed = 1;
  /// The estimator's settings; its period_s is set to control_period_s and its drive_lag_s to
  /// drive_lag_s of the joint.
  ident::EstimatorParams estimator;
  /// Each joint's drive lag [s] (its voltage loop's time constant) as the drive's datasheet
  /// states it, divided out of the fit (ident::EstimatorParams::drive_lag_s); 0: none, the
  /// default: on the calibrated arm the rigid model is better off without kDatasheetDriveLag_s
  /// (its compliance then dominates, docs/commissioning.md). The estimator never reads the
  /// simulated arm's model.
  std::array<double, kJointCount> drive_lag_s{};
};

using ArmModels = std::array<ident::JointModel, kJointCount>;

/// The per-joint parameters commission_in_process() gives each JointCommissioner (joint_index
/// 0-3), shared with the live mrac-commission so that both excite alike.
ident::JointCommissioningParams joint_commissioning_params(const CommissioningSpec& spec,
                                                           int joint_index);

/// The whole run's length [s]: settle, the excitation(s), settle.
double commissioning_duration_s(const CommissioningSpec& spec) noexcept;

/// Commissions every joint of a fresh arm built from `arm` (at rest at its initial pose, brakes
/// released). Errors: an invalid spec, a bound that would be crossed (the arm is then left at
/// 0 V; the message names the joint, the bound and the time), or a fit that failed.
Result<ArmModels> commission_in_process(const sim::ArmModel& arm, const CommissioningSpec& spec);

/// mrac_dr's projection box around `nominal`, by deploy/control/paper.yaml's rule: k1 and φ
/// within [¼, 4]× their ideal values (k1 with and without g_s), k2 within ±max(120/s, a) of
/// damping.
control::GainBounds projection_around(const control::NominalJointModel& nominal,
                                      const control::ReferenceModelParams& reference) noexcept;

/// `laws` with each joint's nominal model (the paper's MRAC initial gains and mrac_dr's
/// nominal model) replaced by the commissioned K, a and g_s; mrac_dr's projection box, when
/// on, is recentred on it (projection_around()) since its initial gains must lie in it.
JointLawParams with_commissioned_nominal(JointLawParams laws, const ArmModels& models);

}  // namespace mrac::experiment
