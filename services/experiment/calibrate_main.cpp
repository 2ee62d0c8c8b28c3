// mrac-calibrate: the simulated arm against the paper's lab arm (docs/arm.md). With
// Table 1's gains it measures, per joint, the Table 1 PID's RMS error at both speeds (Tables 2
// and 3), the Ziegler-Nichols ultimate gain and period that Table 1's PID implies
// (Ku = Kp/0.6, Tu = 8 Kd/Kp) and the linearised K at the initial pose against 1/M of the TDE
// row; prints target, reached and residual. With --fit it first searches, per joint, the
// motor winding (kt and R scaled at constant motor constant), the gear's viscous friction and
// the drive's dead time and lag within plausible ranges, and prints the fitted keys.
//   mrac-calibrate [--robot deploy/robots/arm4.yaml] [--control deploy/control/paper.yaml]
//                  [--fit] [--rounds N] [--root R]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "mrac/config/arm_config.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/experiment/run_loop.hpp"
#include "mrac/experiment/zn_tuning.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/sim/linearised_joint_model.hpp"
#include "scenario.hpp"

namespace {

using namespace mrac;
using namespace mrac::experiment;

// Table 1: Kp, Kd of the PID and M of the TDE-NTSM row.
constexpr std::array<double, 4> kPaperKp{0.552, 0.17, 0.15, 0.122};
constexpr std::array<double, 4> kPaperKd{0.006, 0.004, 0.0039, 0.0015};
constexpr std::array<double, 4> kPaperM{4.2e-4, 9.1e-5, 9.7e-5, 2.23e-5};

// One target: what the paper gives, the tolerance factor the issue allows.
struct Target {
  const char* name;
  double paper;
  double tolerance;       // reached/paper within [1/(1+tol) .. (1+tol)] in log terms; see within()
  bool symmetric_factor;  // true: within a factor (1 + tol); false: within +-tol
};

struct JointReached {
  double pid_slow_deg = 0.0;
  double pid_fast_deg = 0.0;
  double ku_v_per_deg = 0.0;
  double tu_s = 0.0;
  double k_deg_s2_per_v = 0.0;
  bool zn_found = false;
};

std::array<Target, 5> targets(int j) {
  const auto i = static_cast<std::size_t>(j);
  const Speed& slow = kSpeeds[0];
  const Speed& fast = kSpeeds[1];
  return {{{"PID RMS slow [deg]", (*paper_rms_deg(control::LawId::kPid, slow))[i], 0.3, false},
           {"PID RMS fast [deg]", (*paper_rms_deg(control::LawId::kPid, fast))[i], 0.3, false},
           {"Ku [V/deg]", kPaperKp[i] / 0.6, 0.3, false},
           {"Tu [s]", 8.0 * kPaperKd[i] / kPaperKp[i], 0.4, false},
           {"K [deg/s^2/V] vs 1/M", 1.0 / kPaperM[i], 1.0, true}}};
}

std::array<double, 5> reached_values(const JointReached& r) {
  return {r.pid_slow_deg, r.pid_fast_deg, r.ku_v_per_deg, r.tu_s, r.k_deg_s2_per_v};
}

bool within(const Target& t, double value) {
  if (t.symmetric_factor) {
    return value >= t.paper / (1.0 + t.tolerance) && value <= t.paper * (1.0 + t.tolerance);
  }
  return value >= t.paper * (1.0 - t.tolerance) && value <= t.paper * (1.0 + t.tolerance);
}

// The fit's cost of one residual: log error in units of the tolerance.
double cost_of(const Target& t, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    return 100.0;
  }
  const double scale =
      t.symmetric_factor ? std::log(1.0 + t.tolerance) : std::log(1.0 + t.tolerance);
  const double r = std::log(value / t.paper) / scale;
  return r * r;
}

OscillationTest zn_test(bool quick) {
  OscillationTest test;
  if (quick) {
    test.bisection_steps = 14;
  }
  return test;
}

std::array<JointReached, 4> pid_rms(const sim::ArmModel& arm, const JointLawParams& laws) {
  std::array<JointReached, 4> out{};
  const Scenario paper = *find_scenario("paper");
  for (const Speed& speed : kSpeeds) {
    auto result = run(arm, laws, run_spec(paper, control::LawId::kPid, speed));
    for (std::size_t j = 0; j < 4; ++j) {
      const double rms = result ? result->summary.rms_deg[j] : 1e9;
      (std::string(speed.name) == "slow" ? out[j].pid_slow_deg : out[j].pid_fast_deg) = rms;
    }
  }
  return out;
}

void measure_joint(const sim::ArmModel& arm, int j, bool quick, JointReached& r) {
  const auto ult = find_ultimate_gain(arm, j, zn_test(quick));
  r.zn_found = ult.found;
  r.ku_v_per_deg = ult.ku_v_per_deg;
  r.tu_s = ult.tu_s;
  sim::JointVector q0;
  for (int k = 0; k < 4; ++k) {
    q0(k) = rad_from_deg(arm.joints[static_cast<std::size_t>(k)].initial_position_deg);
  }
  r.k_deg_s2_per_v = sim::linearised_joint_model(arm, j, q0).gain_deg_s2_per_v;
}

std::array<JointReached, 4> measure(const sim::ArmModel& arm, const JointLawParams& laws,
                                    bool quick) {
  std::array<JointReached, 4> out = pid_rms(arm, laws);
  for (int j = 0; j < 4; ++j) {
    measure_joint(arm, j, quick, out[static_cast<std::size_t>(j)]);
  }
  return out;
}

double joint_cost(int j, const JointReached& r) {
  const auto t = targets(j);
  const auto v = reached_values(r);
  double cost = r.zn_found ? 0.0 : 100.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    cost += cost_of(t[k], v[k]);
  }
  return cost;
}

// The fitted quantities of one joint, applied to a copy of the base model.
struct JointFit {
  double winding_scale = 1.0;  // kt x s, R x s^2, current limit / s: the same motor constant
  double viscous_nm_s_per_rad = 0.0;
  double dead_time_s = 0.0;
  double lag_s = 0.0;
};
constexpr std::array<std::array<double, 2>, 4> kBounds{{
    {0.35, 3.0},     // winding scale: catalogue windings of one frame span about 10x in kt
    {0.005, 30.0},   // gear drag [N m s/rad]
    {0.0005, 0.03},  // dead time [s]: DAQ output, drive input filter
    {0.0005, 0.03},  // drive voltage loop [s]
}};

double& field(JointFit& fit, int k) {
  switch (k) {
    case 0:
      return fit.winding_scale;
    case 1:
      return fit.viscous_nm_s_per_rad;
    case 2:
      return fit.dead_time_s;
    default:
      return fit.lag_s;
  }
}

sim::ArmModel with_fits(const sim::ArmModel& base, const std::array<JointFit, 4>& fits) {
  sim::ArmModel model = base;
  for (std::size_t j = 0; j < 4; ++j) {
    sim::JointParameters& joint = model.joints[j];
    const sim::JointParameters& from = base.joints[j];
    const JointFit& f = fits[j];
    joint.torque_constant_nm_per_a = from.torque_constant_nm_per_a * f.winding_scale;
    joint.resistance_ohm = from.resistance_ohm * f.winding_scale * f.winding_scale;
    joint.current_limit_a = from.current_limit_a / f.winding_scale;
    joint.viscous_friction_nm_s_per_rad = f.viscous_nm_s_per_rad;
    joint.drive_dead_time_s = f.dead_time_s;
    joint.drive_time_constant_s = f.lag_s;
  }
  return model;
}

void print_table(const std::array<JointReached, 4>& reached, int& met, int& total) {
  std::printf("%-6s %-22s %12s %12s %10s  %s\n", "joint", "target", "paper", "reached", "residual",
              "within");
  for (int j = 0; j < 4; ++j) {
    const auto t = targets(j);
    const auto v = reached_values(reached[static_cast<std::size_t>(j)]);
    for (std::size_t k = 0; k < t.size(); ++k) {
      const bool ok = within(t[k], v[k]);
      met += ok ? 1 : 0;
      ++total;
      const std::string band = t[k].symmetric_factor ? "factor 2" : (k == 3 ? "+-40%" : "+-30%");
      std::printf("%-6d %-22s %12.5g %12.5g %+9.1f%%  %s (%s)\n", j + 1, t[k].name, t[k].paper,
                  v[k], 100.0 * (v[k] / t[k].paper - 1.0), ok ? "yes" : "NO", band.c_str());
    }
  }
}

void print_fit(const sim::ArmModel& model) {
  std::printf("\nfitted keys (arm.joints[]):\n");
  for (std::size_t j = 0; j < 4; ++j) {
    const sim::JointParameters& joint = model.joints[j];
    std::printf(
        "  joint %zu: resistance_ohm: %.4g  torque_constant_nm_per_a: %.4g  current_limit_a: %.3g"
        "  viscous_friction_nm_s_per_rad: %.4g  drive_dead_time_s: %.4g  "
        "drive_time_constant_s: %.4g\n",
        j + 1, joint.resistance_ohm, joint.torque_constant_nm_per_a, joint.current_limit_a,
        joint.viscous_friction_nm_s_per_rad, joint.drive_dead_time_s, joint.drive_time_constant_s);
  }
}

sim::ArmModel fit(const sim::ArmModel& base, const JointLawParams& laws, int rounds) {
  std::array<JointFit, 4> fits{};
  for (std::size_t j = 0; j < 4; ++j) {
    fits[j] = {1.0, std::max(base.joints[j].viscous_friction_nm_s_per_rad, 0.005),
               std::max(base.joints[j].drive_dead_time_s, 0.0005),
               std::max(base.joints[j].drive_time_constant_s, 0.0005)};
  }
  auto reached = measure(with_fits(base, fits), laws, true);
  double step = 1.6;
  for (int round = 0; round < rounds; ++round) {
    for (int j = 0; j < 4; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      for (int k = 0; k < 4; ++k) {
        for (const double factor : {step, 1.0 / step}) {
          std::array<JointFit, 4> trial = fits;
          double& value = field(trial[uj], k);
          double upper = kBounds[static_cast<std::size_t>(k)][1];
          if (k == 1) {
            // Gear drag acts on the motor side of a compliant joint: keep b/(N^2 Jm) within
            // what RK4 resolves at max_step_s.
            const sim::JointParameters& joint = base.joints[uj];
            upper = std::min(upper, 2.0 * joint.gear_ratio * joint.gear_ratio *
                                        joint.rotor_inertia_kg_m2 / base.max_step_s);
          }
          value = std::clamp(value * factor, kBounds[static_cast<std::size_t>(k)][0], upper);
          const sim::ArmModel model = with_fits(base, trial);
          auto pid = pid_rms(model, laws);
          JointReached r = pid[uj];
          measure_joint(model, j, true, r);
          if (joint_cost(j, r) < joint_cost(j, reached[uj])) {
            fits = trial;
            for (std::size_t i = 0; i < 4; ++i) {
              const double ku = reached[i].ku_v_per_deg;
              const double tu = reached[i].tu_s;
              const double kk = reached[i].k_deg_s2_per_v;
              const bool found = reached[i].zn_found;
              reached[i] = pid[i];
              reached[i].ku_v_per_deg = ku;
              reached[i].tu_s = tu;
              reached[i].k_deg_s2_per_v = kk;
              reached[i].zn_found = found;
            }
            reached[uj] = r;
            break;
          }
        }
      }
      std::printf("round %d joint %d: cost %.3f  (s %.3g, b %.3g, dead %.4g, lag %.4g)\n",
                  round + 1, j + 1, joint_cost(j, reached[uj]), fits[uj].winding_scale,
                  fits[uj].viscous_nm_s_per_rad, fits[uj].dead_time_s, fits[uj].lag_s);
      std::fflush(stdout);
    }
    step = std::sqrt(step);
  }
  return with_fits(base, fits);
}

service::Outcome run_calibrate(service::Main& main) {
  CLI::App& app = main.app;
  std::string robot = "deploy/robots/arm4.yaml";
  std::string control = "deploy/control/paper.yaml";
  std::string root;
  bool do_fit = false;
  int rounds = 6;
  app.add_option("--robot", robot, "Robot file (its arm: section)");
  app.add_option("--control", control, "Control-law parameters (Table 1's PID)");
  app.add_option("--root", root, "Repository root (default: found from the executable)");
  app.add_flag("--fit", do_fit, "Search winding, gear drag, dead time and lag per joint first");
  app.add_option("--rounds", rounds, "Rounds of the coordinate search")->check(CLI::Range(1, 50));
  if (const auto code = main.start()) {
    return *code;
  }
  auto project = service::project_root(root);
  if (!project) {
    return service::bad_input(project.error());
  }
  auto model = config::load_arm_model_file(service::resolve(*project, robot).string());
  auto config = config::load_control_config_file(service::resolve(*project, control).string());
  if (!model || !config) {
    return service::bad_input(!model ? model.error() : config.error());
  }
  if (config->joints.size() != 4) {
    return service::bad_input(control + ": 4 joints needed");
  }
  JointLawParams laws;
  for (std::size_t j = 0; j < 4; ++j) {
    laws[j] = config->joints[j];
  }
  sim::ArmModel arm = *model;
  if (do_fit) {
    arm = fit(arm, laws, rounds);
    print_fit(arm);
    std::printf("\n");
  }
  std::printf("calibration of %s against the paper's lab arm (Table 1 gains, 100 Hz)\n",
              robot.c_str());
  int met = 0;
  int total = 0;
  print_table(measure(arm, laws, false), met, total);
  std::printf("%d of %d targets within their band\n", met, total);
  return service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-calibrate",
       .about = "mrac-calibrate: the simulated arm against the paper's lab arm (docs/arm.md)",
       .common_options = false,
       .log_file_option = true,
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr},
      argc, argv, run_calibrate);
}
