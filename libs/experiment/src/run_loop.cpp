#include "mrac/experiment/run_loop.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "mrac/sim/arm.hpp"

namespace mrac::experiment {

control::SetpointDeg cycle_setpoint(const SineTrajectory& trajectory, std::int64_t cycle,
                                    double period_s) noexcept {
  if (cycle <= 0) {
    return {};  // the planner still holds q(0) = 0 at rest
  }
  // eq. (19) and its exact derivatives.
  const double t_s = static_cast<double>(cycle) * period_s;
  const double omega_rad_s = 2.0 * std::numbers::pi / trajectory.period_s;
  const double angle_rad = 2.0 * std::numbers::pi * t_s / trajectory.period_s;
  const double a = trajectory.amplitude_deg;
  return {.position_deg = a * std::sin(angle_rad),
          .velocity_deg_s = a * omega_rad_s * std::cos(angle_rad),
          .acceleration_deg_s2 = -a * omega_rad_s * omega_rad_s * std::sin(angle_rad)};
}

control::MeasurementDeg quantised_measurement(std::int32_t counts, std::int32_t previous_counts,
                                              double resolution_deg, double period_s) noexcept {
  const auto delta = static_cast<std::int64_t>(counts) - previous_counts;
  return {.position_deg = static_cast<double>(counts) * resolution_deg,
          .velocity_deg_s = static_cast<double>(delta) * resolution_deg / period_s};
}

double round_to_millivolts(double voltage_v) noexcept {
  return std::round(voltage_v * 1000.0) / 1000.0;
}

namespace {

Result<void> validate(const RunSpec& spec) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(spec.control_period_s)) {
    return fail("control_period_s must be > 0, got " + std::to_string(spec.control_period_s));
  }
  if (!positive(spec.duration_s)) {
    return fail("duration_s must be > 0, got " + std::to_string(spec.duration_s));
  }
  if (!positive(spec.trajectory.period_s) || !std::isfinite(spec.trajectory.amplitude_deg)) {
    return fail("the trajectory needs a finite amplitude and a period > 0");
  }
  if (!std::isfinite(spec.window_start_s)) {
    return fail("window_start_s must be finite");
  }
  if (spec.payload && !(std::isfinite(spec.payload->time_s) && spec.payload->mass_kg >= 0.0)) {
    return fail("the payload step needs a finite time and a mass >= 0");
  }
  return {};
}

}  // namespace

Result<RunResult> run(const sim::ArmModel& arm_model, const JointLawParams& laws,
                      const RunSpec& spec) {
  if (auto ok = validate(spec); !ok) {
    return std::unexpected(ok.error());
  }
  const double period_s = spec.control_period_s;
  std::vector<control::JointLaw> joint_laws;
  joint_laws.reserve(kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    auto law = control::JointLaw::create(spec.law, laws[static_cast<std::size_t>(j)], period_s);
    if (!law) {
      return prefix(law.error(), "joint " + std::to_string(j + 1));
    }
    joint_laws.push_back(*law);
  }

  sim::Arm arm(arm_model);
  for (int j = 0; j < kJointCount; ++j) {
    arm.set_brake(j, false);
  }
  const auto last_cycle = static_cast<std::int64_t>(std::llround(spec.duration_s / period_s));
  RunResult result;
  result.cycles.reserve(static_cast<std::size_t>(last_cycle) + 1);
  std::array<std::int32_t, kJointCount> previous_counts{};
  for (int j = 0; j < kJointCount; ++j) {
    previous_counts[static_cast<std::size_t>(j)] = arm.encoder_counts(j);  // c(−1) = c(0)
  }
  bool payload_added = false;

  for (std::int64_t n = 0; n <= last_cycle; ++n) {
    CycleRecord& record = result.cycles.emplace_back();
    record.t_s = static_cast<double>(n) * period_s;
    const control::SetpointDeg setpoint = cycle_setpoint(spec.trajectory, n, period_s);
    for (int j = 0; j < kJointCount; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const std::int32_t counts = arm.encoder_counts(j);
      const control::MeasurementDeg measurement = quantised_measurement(
          counts, previous_counts[i], arm_model.joints[i].encoder_resolution_deg, period_s);
      previous_counts[i] = counts;
      const double u_v =
          round_to_millivolts(joint_laws[i].step(measurement, setpoint, period_s).voltage_v);
      arm.set_command_v(j, u_v);

      const control::LawDiagnostics diagnostics = joint_laws[i].diagnostics();
      record.theta_d_deg[i] = setpoint.position_deg;
      record.theta_deg[i] = measurement.position_deg;
      record.e_deg[i] = measurement.position_deg - setpoint.position_deg;
      record.u_v[i] = u_v;
      record.k1[i] = diagnostics.k1;
      record.k2[i] = diagnostics.k2;
      record.phi[i] = diagnostics.phi;
      record.d[i] = diagnostics.disturbance_estimate;
    }
    if (spec.payload && !payload_added && record.t_s >= spec.payload->time_s) {
      arm.set_payload_kg(arm_model.payload_kg + spec.payload->mass_kg);
      payload_added = true;
    }
    arm.advance(period_s);  // zero-order hold of u(n) over [t(n), t(n+1)]
  }
  result.summary = summarise(result.cycles, spec.window_start_s);
  return result;
}

}  // namespace mrac::experiment
