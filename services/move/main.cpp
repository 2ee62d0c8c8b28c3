// mrac-move --stop [--category 0|1|2] | --reset | --goal d1,d2,d3,d4 | --sine T=<s>[,A=<deg>]
// | --hold: publishes one request, waits for it to be acknowledged and (motions, unless
// --no-wait) for the planner's MotionResult; exits 1 on a rejection or an abort.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>

#include "move_client.hpp"
#include "mrac/common/units.hpp"
#include "mrac/launch/operator_args.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/run_main.hpp"

namespace {

constexpr int kExitNotDelivered = mrac::service::kExitFailure;
constexpr int kExitRejected = mrac::service::kExitFailure;  ///< rejected or aborted by the planner

struct Cli {
  bool stop = false;
  bool reset = false;
  bool hold = false;
  std::string category, goal, speed, sine, duration, wait;
};

// The checked request, or the message naming the option, the value and the allowed range.
mrac::Result<mrac::move::Request> to_request(const CLI::App& app, const Cli& cli) {
  using mrac::fail;
  namespace launch = mrac::launch;
  const int actions = static_cast<int>(cli.stop) + static_cast<int>(cli.reset) +
                      static_cast<int>(cli.hold) + static_cast<int>(app.count("--goal")) +
                      static_cast<int>(app.count("--sine"));
  if (actions != 1) {
    return fail("give exactly one of --stop, --reset, --goal, --sine, --hold (got " +
                std::to_string(actions) + ")");
  }
  const auto only_with = [&](const char* option, bool allowed, const char* action) {
    return app.count(option) == 0 || allowed ? std::string()
                                             : std::string(option) + " goes only with " + action;
  };
  for (const auto& problem : {only_with("--category", cli.stop, "--stop"),
                              only_with("--speed", app.count("--goal") > 0, "--goal"),
                              only_with("--duration-s", app.count("--sine") > 0, "--sine")}) {
    if (!problem.empty()) {
      return fail(problem);
    }
  }
  if (cli.stop) {
    mrac::move::StopRequest stop;
    if (app.count("--category") > 0) {
      auto category = launch::parse_integer(cli.category, 0, 2);
      if (!category) {
        return mrac::prefix(category.error(), "--category");
      }
      stop.category = static_cast<std::uint8_t>(*category);
    }
    return stop;
  }
  if (cli.reset) {
    return mrac::move::ResetRequest{};
  }
  if (cli.hold) {
    return mrac::move::HoldRequest{};
  }
  if (app.count("--goal") > 0) {
    auto goal_deg = launch::parse_goal_deg(cli.goal);
    if (!goal_deg) {
      return mrac::prefix(goal_deg.error(), "--goal");
    }
    mrac::move::GoalRequest goal;
    for (std::size_t i = 0; i < goal.position_rad.size(); ++i) {
      goal.position_rad[i] = mrac::rad_from_deg((*goal_deg)[i]);
    }
    if (app.count("--speed") > 0) {
      auto speed = launch::parse_number(cli.speed);
      if (!speed) {
        return mrac::prefix(speed.error(), "--speed");
      }
      if (*speed <= 0.0 || *speed > 1.0) {
        return fail("--speed: " + cli.speed + " is out of range (0, 1] of the joint limits");
      }
      goal.velocity_scale = *speed;
    }
    return goal;
  }
  auto sine_args = launch::parse_sine_args(cli.sine);
  if (!sine_args) {
    return mrac::prefix(sine_args.error(), "--sine: '" + cli.sine + "'");
  }
  mrac::move::SineRequest sine;
  sine.period_s = sine_args->period_s;
  sine.amplitude_rad =
      mrac::rad_from_deg(sine_args->amplitude_deg.value_or(launch::kPaperSineAmplitude_deg));
  if (app.count("--duration-s") > 0) {
    auto duration = launch::parse_number(cli.duration);
    if (!duration) {
      return mrac::prefix(duration.error(), "--duration-s");
    }
    if (*duration < 0.0 || *duration > 86400.0) {
      return fail("--duration-s: " + cli.duration +
                  " is out of range [0, 86400] s (0: until the "
                  "next request)");
    }
    sine.duration_s = *duration;
  }
  return sine;
}

mrac::service::Outcome run(mrac::service::Main& main) {
  CLI::App& app = main.app;
  const mrac::service::CommonOptions& common = main.common;
  Cli cli;
  app.add_flag("--stop", cli.stop, "Stop (SafetyCommand to the supervisor)");
  app.add_option("--category", cli.category, "Stop category 0, 1 or 2 (IEC 60204-1; default 1)")
      ->type_name("{0,1,2}");
  app.add_flag("--reset", cli.reset, "Reset a stop or a latched fault");
  app.add_option("--goal", cli.goal, "Point-to-point goal d1,d2,d3,d4 in degrees")
      ->type_name("DEG,DEG,DEG,DEG");
  app.add_option("--speed", cli.speed, "--goal: velocity scale (0, 1] of the limits (1)")
      ->type_name("FLOAT");
  app.add_option("--sine", cli.sine, "The paper's sinusoid: T=<s>[,A=<deg>] (A default 30)")
      ->type_name("T=S[,A=DEG]");
  app.add_option("--duration-s", cli.duration, "--sine: seconds to run (0: until the next request)")
      ->type_name("FLOAT");
  app.add_flag("--hold", cli.hold, "Hold the current position");
  app.add_option("--wait-s", cli.wait,
                 "Seconds to wait for a subscriber and its ack, and for the planner's answer (5)")
      ->type_name("FLOAT");
  bool no_wait = false;
  app.add_flag("--no-wait", no_wait,
               "Motion requests: exit once acknowledged, without waiting for the planner's "
               "MotionResult (accepted/rejected, then done/aborted)");
  if (const auto code = main.parse()) {
    return *code;
  }
  auto request = to_request(app, cli);
  if (!request) {
    return mrac::service::bad_input(request.error());
  }
  std::chrono::milliseconds wait(5000);
  if (app.count("--wait-s") > 0) {
    auto wait_s = mrac::launch::parse_number(cli.wait);
    if (!wait_s || *wait_s < 0.1 || *wait_s > 60.0) {
      return mrac::service::bad_input(
          "--wait-s: " +
          (wait_s ? cli.wait + " is out of range [0.1, 60] s" : wait_s.error().message));
    }
    wait = std::chrono::milliseconds(static_cast<std::int64_t>(*wait_s * 1000.0));
  }
  if (const auto code = main.start()) {
    return *code;
  }
  auto participant = mrac::service::make_participant(common, "mrac-move");
  if (!participant) {
    return mrac::service::failure(participant.error());
  }
  const std::string what = mrac::move::describe(*request);
  const char* topic = mrac::move::topic_of(*request);
  using mrac::wire::MotionResultStatus;
  const auto on_accepted = [&](const mrac::move::MotionOutcome& accepted) {
    std::printf("mrac-move: %s accepted by the planner (%s); waiting for it to finish\n",
                what.c_str(), accepted.reason.c_str());
    std::fflush(stdout);
  };
  auto outcome = mrac::move::send(**participant, *request, wait, !no_wait, on_accepted);
  if (!outcome) {
    std::fprintf(stderr, "mrac-move: %s not delivered: %s\n", what.c_str(),
                 outcome.error().message.c_str());
    return kExitNotDelivered;
  }
  if (std::string(topic) == "SafetyCommand" || no_wait) {
    std::printf("mrac-move: %s sent on %s (domain %u) and acknowledged\n", what.c_str(), topic,
                common.domain_id);
    return mrac::service::kExitOk;
  }
  if (outcome->status == MotionResultStatus::kRejected ||
      outcome->status == MotionResultStatus::kAborted) {
    std::fprintf(stderr, "mrac-move: %s %s by the planner: %s\n", what.c_str(),
                 mrac::move::status_name(outcome->status), outcome->reason.c_str());
    return kExitRejected;
  }
  std::printf("mrac-move: %s %s (domain %u): %s\n", what.c_str(),
              mrac::move::status_name(outcome->status), common.domain_id, outcome->reason.c_str());
  return mrac::service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-move",
       .about = "mrac-move: stop, reset, or give the planner a new motion",
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr,
       .log_level = "warn",
       .aliases = {{"--duration", "--duration-s"}, {"--wait", "--wait-s"}}},
      argc, argv, run);
}
