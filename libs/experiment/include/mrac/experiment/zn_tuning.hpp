#pragma once
/// Ziegler–Nichols' closed-loop ("second") method on the simulated arm: per joint, a
/// proportional-only loop, quantised like the wire, whose gain is raised until the joint
/// oscillates steadily; Ku is that gain and Tu the oscillation period (docs/experiment.md).
#include "mrac/common/error.hpp"
#include "mrac/control/pid.hpp"
#include "mrac/experiment/run_loop.hpp"
#include "mrac/sim/arm_model.hpp"

namespace mrac::experiment {

struct UltimateGain {
  bool found = false;
  double ku_v_per_deg = 0.0;  ///< the gain at the stability limit
  double tu_s = 0.0;          ///< the period of the sustained oscillation
  double amplitude_deg = 0.0; ///< of the oscillation at Ku
};

struct OscillationTest {
  double control_period_s = 0.01;
  double step_deg = 2.0;       ///< setpoint step that starts the experiment
  double duration_s = 8.0;     ///< simulated time per trial gain
  double min_gain_v_per_deg = 1e-3;
  double max_gain_v_per_deg = 100.0;
  int bisection_steps = 40;
};

/// The other joints are held by their brakes; `joint_index` is 0-3.
UltimateGain find_ultimate_gain(const sim::ArmModel& model, int joint_index,
                                const OscillationTest& test);

/// The growth of the oscillation in a P loop with gain `kp_v_per_deg`: the ratio of the mean
/// |error| peak over the last quarter of the run to the one over the second quarter
/// (> 1 growing, < 1 decaying), and the mean period between peaks [s].
struct OscillationMeasure {
  double growth = 0.0;
  double period_s = 0.0;
  double amplitude_deg = 0.0;
};
OscillationMeasure measure_oscillation(const sim::ArmModel& model, int joint_index,
                                       double kp_v_per_deg, const OscillationTest& test);

/// `pid_zn` (docs/experiment.md): Ku and Tu per joint on `model`, then classic Ziegler-Nichols PID gains
/// (Kp = 0.6 Ku, Ti = Tu/2, Td = Tu/8) with a derivative filter Td/10, at least one period.
struct ZnTuning {
  JointValues ku_v_per_deg{};
  JointValues tu_s{};
  JointLawParams laws;  ///< the input laws with the tuned PID
};
/// Errors: a joint without a sustained oscillation in the gain range (named).
Result<ZnTuning> zn_tuned_laws(const sim::ArmModel& model, JointLawParams laws,
                               const OscillationTest& test);

}  // namespace mrac::experiment
