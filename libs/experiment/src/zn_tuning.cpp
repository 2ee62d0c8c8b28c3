#include "mrac/experiment/zn_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mrac/experiment/run_loop.hpp"
#include "mrac/sim/arm.hpp"

namespace mrac::experiment {
namespace {

// Local maxima of |e| (one per half oscillation), with their times.
struct Peak {
  double t_s;
  double value;
};

}  // namespace

OscillationMeasure measure_oscillation(const sim::ArmModel& model, int joint_index,
                                       double kp_v_per_deg, const OscillationTest& test) {
  sim::Arm arm(model);
  for (int j = 0; j < sim::kJointCount; ++j) {
    arm.set_brake(j, j != joint_index);
  }
  const double resolution = model.joints[static_cast<std::size_t>(joint_index)].encoder_resolution_deg;
  const auto cycles = static_cast<std::int64_t>(test.duration_s / test.control_period_s);
  std::vector<double> error(static_cast<std::size_t>(cycles));
  std::int32_t previous = arm.encoder_counts(joint_index);
  for (std::int64_t n = 0; n < cycles; ++n) {
    const std::int32_t counts = arm.encoder_counts(joint_index);
    const auto meas = quantised_measurement(counts, previous, resolution, test.control_period_s);
    previous = counts;
    const double e = test.step_deg - meas.position_deg;
    error[static_cast<std::size_t>(n)] = e;
    const double u = std::clamp(kp_v_per_deg * e, -model.command_limit_v, model.command_limit_v);
    arm.set_command_v(joint_index, round_to_millivolts(u));
    arm.advance(test.control_period_s);
  }
  // Oscillation about the final mean (gravity or friction may leave an offset).
  double mean = 0.0;
  const std::size_t half = error.size() / 2;
  for (std::size_t i = half; i < error.size(); ++i) {
    mean += error[i];
  }
  mean /= static_cast<double>(error.size() - half);
  std::vector<Peak> peaks;
  for (std::size_t i = 1; i + 1 < error.size(); ++i) {
    const double a = std::abs(error[i] - mean);
    if (a > std::abs(error[i - 1] - mean) && a >= std::abs(error[i + 1] - mean) && a > resolution) {
      peaks.push_back({static_cast<double>(i) * test.control_period_s, a});
    }
  }
  OscillationMeasure out;
  const double quarter = test.duration_s / 4.0;
  double second = 0, last = 0;
  int n_second = 0, n_last = 0;
  for (const auto& p : peaks) {
    if (p.t_s >= quarter && p.t_s < 2 * quarter) {
      second += p.value;
      ++n_second;
    } else if (p.t_s >= 3 * quarter) {
      last += p.value;
      ++n_last;
    }
  }
  if (n_second == 0 || n_last == 0) {
    return out;  // no oscillation left: decayed
  }
  out.growth = (last / n_last) / (second / n_second);
  out.amplitude_deg = last / n_last;
  // Peaks of |e| come twice per period.
  std::vector<double> late;
  for (const auto& p : peaks) {
    if (p.t_s >= 2 * quarter) {
      late.push_back(p.t_s);
    }
  }
  if (late.size() >= 3) {
    out.period_s = 2.0 * (late.back() - late.front()) / static_cast<double>(late.size() - 1);
  }
  return out;
}

UltimateGain find_ultimate_gain(const sim::ArmModel& model, int joint_index,
                                const OscillationTest& test) {
  // Sustained: after the transient the oscillation keeps at least a quarter of the step (a
  // stable loop decays to the encoder's quantisation noise; an unstable one grows into the
  // ±5 V clamp).
  const auto growing = [&](double kp) {
    const auto m = measure_oscillation(model, joint_index, kp, test);
    return m.growth >= 0.98 && m.amplitude_deg > 0.25 * test.step_deg;
  };
  // Scan up for the first stable gain (a gravity-loaded joint falls away at very low gains),
  // then for the first unstable one above it; bisect in log(gain) between the two.
  UltimateGain out;
  double lo = test.min_gain_v_per_deg;
  while (lo < test.max_gain_v_per_deg && growing(lo)) {
    lo *= 1.5;
  }
  double hi = lo * 1.5;
  while (hi < test.max_gain_v_per_deg && !growing(hi)) {
    lo = hi;
    hi *= 1.5;
  }
  if (hi >= test.max_gain_v_per_deg) {
    return out;
  }
  for (int i = 0; i < test.bisection_steps; ++i) {
    const double mid = std::sqrt(lo * hi);
    (growing(mid) ? hi : lo) = mid;
  }
  const auto m = measure_oscillation(model, joint_index, hi, test);
  out.found = m.period_s > 0.0;
  out.ku_v_per_deg = hi;
  out.tu_s = m.period_s;
  out.amplitude_deg = m.amplitude_deg;
  return out;
}

Result<ZnTuning> zn_tuned_laws(const sim::ArmModel& model, JointLawParams laws,
                               const OscillationTest& test) {
  ZnTuning tuning;
  for (int j = 0; j < kJointCount; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const UltimateGain ult = find_ultimate_gain(model, j, test);
    if (!ult.found) {
      return fail("pid_zn: joint " + std::to_string(j + 1) +
                  ": no sustained oscillation found in the gain range");
    }
    tuning.ku_v_per_deg[i] = ult.ku_v_per_deg;
    tuning.tu_s[i] = ult.tu_s;
    laws[i].pid.gains = control::ziegler_nichols(ult.ku_v_per_deg, ult.tu_s);
    laws[i].pid.derivative_filter_time_constant_s =
        std::max(ult.tu_s / 8.0 / 10.0, test.control_period_s);
  }
  tuning.laws = laws;
  return tuning;
}

}  // namespace mrac::experiment
