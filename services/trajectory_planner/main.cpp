// mrac-planner: publishes each gateway cycle's JointSetpoint (docs/planning.md).
//   mrac-planner --robot deploy/robots/arm4.yaml --rate 100 --trajectory sine:T=20,A=30
//                [--duration 40] [--acceleration-limit-deg-s2 360] [--jerk-limit-deg-s3 3600]
#include <spdlog/spdlog.h>

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "mrac/common/units.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/rt_cli.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"
#include "planner_node.hpp"

namespace {

using namespace mrac;

constexpr double kDefaultAmplitude_deg = 30.0;  // eq. (19)

struct LimitOptions {
  double velocity_deg_s = 0.0;  // 0 = each joint's rated limit from the robot file
  double acceleration_deg_s2 = 360.0;
  double jerk_deg_s3 = 3600.0;
};

Result<double> parse_number(std::string_view text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) {
    return fail("'" + std::string(text) + "' is not a number");
  }
  return value;
}

/// "hold" or "sine:T=<s>[,A=<deg>]": the paper's q(t) = A sin(2πt/T) on every joint.
Result<planner::StartTrajectory> parse_trajectory(const std::string& spec,
                                                  const planning::ArmLimits& limits) {
  const auto bad = [&spec](const std::string& why) {
    return fail("--trajectory '" + spec + "': " + why + " (expected hold or sine:T=<s>[,A=<deg>])");
  };
  planner::StartTrajectory start;
  if (spec == "hold") {
    start.sine = false;
    return start;
  }
  constexpr std::string_view kSine = "sine:";
  if (!spec.starts_with(kSine)) {
    return bad("unknown trajectory");
  }
  double period_s = NAN;
  double amplitude_deg = kDefaultAmplitude_deg;
  std::string_view rest = std::string_view(spec).substr(kSine.size());
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      return bad("'" + std::string(item) + "' is not key=value");
    }
    const std::string_view key = item.substr(0, eq);
    auto value = parse_number(item.substr(eq + 1));
    if (!value) {
      return bad(std::string(key) + ": " + value.error().message);
    }
    if (key == "T") {
      period_s = *value;
    } else if (key == "A") {
      amplitude_deg = *value;
    } else {
      return bad("unknown key '" + std::string(key) + "'");
    }
  }
  if (std::isnan(period_s)) {
    return bad("the period T is required");
  }
  for (auto& joint : start.sine_joints) {
    joint = {0.0, rad_from_deg(amplitude_deg), period_s, 0.0};
  }
  if (const auto check = planning::check_sine(start.sine_joints, limits); !check.ok()) {
    return bad(planning::describe(check));
  }
  return start;
}

/// Joint limits from the robot file, with the planner's acceleration and jerk limits.
Result<planning::ArmLimits> make_limits(const sim::ArmModel& arm, const LimitOptions& options) {
  planning::ArmLimits limits{};
  for (std::size_t i = 0; i < planning::kJointCount; ++i) {
    const sim::JointParameters& joint = arm.joints[i];
    if (options.velocity_deg_s > joint.velocity_limit_deg_s) {
      return fail(fmt::format(
          "--velocity-limit-deg-s {:g} exceeds joint {}'s rated velocity {:g} deg/s (robot file)",
          options.velocity_deg_s, i + 1, joint.velocity_limit_deg_s));
    }
    const double velocity_deg_s =
        options.velocity_deg_s > 0.0 ? options.velocity_deg_s : joint.velocity_limit_deg_s;
    limits[i] = {rad_from_deg(joint.min_position_deg), rad_from_deg(joint.max_position_deg),
                 rad_from_deg(velocity_deg_s), rad_from_deg(options.acceleration_deg_s2),
                 rad_from_deg(options.jerk_deg_s3)};
  }
  return limits;
}

service::Outcome run(service::Main& main) {
  CLI::App& app = main.app;
  std::string robot = "deploy/robots/arm4.yaml";
  double rate_hz = 100.0;
  std::string trajectory = "sine:T=20,A=30";
  double duration_s = 0.0;
  LimitOptions limit_options;
  app.add_option("--robot", robot, "Robot YAML (joint position and velocity limits)");
  app.add_option("--rate", rate_hz, "Gateway cycle rate, Hz")->check(service::control_rate());
  app.add_option("--trajectory", trajectory, "hold | sine:T=<s>[,A=<deg>] (from seq0)")
      ->type_name("hold|sine:T=S[,A=DEG]");
  bool lockstep = false;
  app.add_flag("--lockstep", lockstep,
               "The gateway runs in lock-step: the first setpoints wait for --lockstep-observer");
  std::string observer;
  app.add_option("--lockstep-observer", observer,
                 "Lock-step: the first setpoints also wait for this participant's JointSetpoint "
                 "readers (e.g. mrac-record)");
  app.add_option("--duration-s", duration_s,
                 "Trajectory seconds, then hold 1 s and exit 0 (0 = until SIGTERM)")
      ->check(service::finite_range(0.0, 1e6));
  app.add_option("--velocity-limit-deg-s", limit_options.velocity_deg_s,
                 "Point-to-point velocity limit, deg/s (default: each joint's rated limit)")
      ->check(service::finite_range(0.1, 1e4));
  app.add_option("--acceleration-limit-deg-s2", limit_options.acceleration_deg_s2,
                 "Acceleration limit of moves and stops, deg/s^2")
      ->check(service::finite_range(1.0, 1e5));
  app.add_option("--jerk-limit-deg-s3", limit_options.jerk_deg_s3,
                 "Jerk limit of moves and stops, deg/s^3")
      ->check(service::finite_range(1.0, 1e7));
  if (const auto code = main.start()) {
    return *code;
  }
  // A missing root, a refused robot file, limits or a trajectory the robot cannot follow: bad
  // input (exit 2), as in every service.
  const service::ResolvedPaths* paths = &main.paths();  // checked by start()
  auto arm = config::load_arm_model_file(service::resolve(paths->root, robot).string());
  if (!arm) {
    return service::bad_input("--robot: " + arm.error().message);
  }
  auto limits = make_limits(*arm, limit_options);
  if (!limits) {
    return service::bad_input(limits.error());
  }
  auto start = parse_trajectory(trajectory, *limits);
  if (!start) {
    return service::bad_input(start.error());
  }

  planner::NodeConfig config;
  config.limits = *limits;
  config.period = std::chrono::nanoseconds(std::llround(1e9 / rate_hz));
  config.start = *start;
  config.duration_s = duration_s;
  config.observer = lockstep ? observer : std::string();

  service::install_stop_handlers();
  auto participant = service::make_participant(main.common, "mrac-planner");
  if (!participant) {
    return service::failure(participant.error());
  }
  auto node = planner::PlannerNode::create(**participant, config);
  if (!node) {
    return service::failure(node.error());
  }
  service::apply_and_log_rt_options(main.rt);
  spdlog::info("trajectory {}, duration {} s, domain {}", trajectory, duration_s,
               main.common.domain_id);
  return (*node)->run();
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-planner",
       .about = "mrac-planner: publishes each gateway cycle's JointSetpoint",
       .rt_options = true,
       .aliases = {{"--duration", "--duration-s"}}},
      argc, argv, run);
}
