#pragma once
/// One run of the paper's experiment: four joints, each under one control law, on the simulated
/// arm, sampled and quantised exactly as the distributed system does it (docs/experiment.md):
/// whole encoder counts, Δcounts/period velocity, whole-millivolt commands, and the planner's
/// hold at cycle 0.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "mrac/common/error.hpp"
#include "mrac/control/joint_law.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

inline constexpr int kJointCount = sim::kJointCount;
using JointValues = std::array<double, kJointCount>;
using JointLawParams = std::array<control::LawParams, kJointCount>;

/// The paper's trajectory, eq. (19): q(t) = A·sin(2πt/T) on every joint.
struct SineTrajectory {
  double amplitude_deg = 30.0;
  double period_s = 20.0;  ///< T: 20 s slow, 10 s fast
};

/// The setpoint of cycle `cycle` at t = cycle·period_s: the planner's hold (q(0) at rest) at
/// cycle 0, the sinusoid with its exact velocity and acceleration from cycle 1 on.
control::SetpointDeg cycle_setpoint(const SineTrajectory& trajectory, std::int64_t cycle,
                                    double period_s) noexcept;

/// What a law sees: position counts·resolution [deg] and velocity Δcounts·resolution/period
/// [deg/s], the drive's velocity actual.
control::MeasurementDeg quantised_measurement(std::int32_t counts, std::int32_t previous_counts,
                                              double resolution_deg, double period_s) noexcept;

/// A command rounded to whole millivolts, as the wire carries it [V].
double round_to_millivolts(double voltage_v) noexcept;

/// A point mass added at the tool point from `time_s` on.
struct PayloadStep {
  double time_s = 20.0;
  double mass_kg = 0.5;
};

/// One run: a law on every joint, one trajectory, one control period.
struct RunSpec {
  control::LawId law = control::LawId::kMrac;
  SineTrajectory trajectory;
  double control_period_s = 0.01;
  double duration_s = 40.0;
  /// RMS "rms_deg" over the cycles with t > window_start_s.
  double window_start_s = 2.0;
  std::optional<PayloadStep> payload;
};

/// One control cycle as the CSV stores it (units: deg, V; the gains in the paper's units).
struct CycleRecord {
  double t_s = 0.0;
  JointValues theta_d_deg{}, theta_deg{}, e_deg{}, u_v{}, k1{}, k2{}, phi{}, d{};
};

struct RunSummary {
  JointValues rms_deg{};       ///< over t > window_start_s
  JointValues rms_full_deg{};  ///< over every cycle
  JointValues max_abs_u_v{};
};

struct RunResult {
  std::vector<CycleRecord> cycles;  ///< n = 0 .. round(duration/period), t_n = n·period
  RunSummary summary;
};

/// Runs `spec` on a fresh arm built from `arm` (at rest at its initial pose, brakes released).
/// Each cycle n: sample the encoders, step every joint's law, round u to mV, apply it and
/// advance the arm by one period. Errors: invalid law parameters or spec.
Result<RunResult> run(const sim::ArmModel& arm, const JointLawParams& laws, const RunSpec& spec);

/// RMS of e over t > window_start_s and over all cycles, and max |u|.
RunSummary summarise(const std::vector<CycleRecord>& cycles, double window_start_s) noexcept;

}  // namespace mrac::experiment
