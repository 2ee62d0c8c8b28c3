// mrac-move: the request reaches a subscriber; with nothing listening it fails clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>

#include "mrac/dds/subscriber.hpp"
#include "mrac/service/dds_setup.hpp"
#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kMove = kBin + "/mrac-move";

// An in-test subscriber of one command topic (the supervisor's or the planner's QoS).
template <class T>
class Probe {
 public:
  // Named like the process it stands in for: mrac-move waits for a reader of that participant.
  explicit Probe(unsigned domain, const char* participant_name = default_name()) {
    service::CommonOptions common;
    common.root = MRAC_SOURCE_DIR;
    common.domain_id = domain;
    auto participant = service::make_participant(common, participant_name);
    EXPECT_TRUE(participant.has_value()) << participant.error().message;
    participant_ = std::move(*participant);
    dds::SubscriberCallbacks<T> callbacks;
    callbacks.on_sample = [this](const T& sample, const dds::SampleMeta&) {
      std::lock_guard lock(mutex_);
      received_ = sample;
      ++count_;
    };
    dds::TopicQos qos;
    qos.preset = dds::QosPreset::kCommand;
    auto reader = dds::Subscriber<T>::create(*participant_, qos, callbacks);
    EXPECT_TRUE(reader.has_value()) << reader.error().message;
    reader_ = std::move(*reader);
  }

  std::optional<T> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }
  int count() {
    std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  static const char* default_name() {
    return std::is_same_v<T, msg::SafetyCommand> ? "mrac-supervisor" : "mrac-planner";
  }
  std::unique_ptr<dds::Participant> participant_;
  std::mutex mutex_;
  std::optional<T> received_;
  int count_ = 0;
  std::unique_ptr<dds::Subscriber<T>> reader_;  // last: destroyed first
};

TEST(Move, StopReachesTheSafetyCommandSubscriber) {
  const std::string dir = fresh_dir("tools_move_stop");
  const unsigned domain = test_domain_id(31);
  Probe<msg::SafetyCommand> supervisor(domain);

  const auto result = run({kMove, "--stop", "--category", "0", "--domain", std::to_string(domain)},
                          30s, dir + "/move.log");

  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "stop category 0 sent on SafetyCommand")) << result.output;
  ASSERT_TRUE(wait_until([&] { return supervisor.count() > 0; }, 2s));
  const auto command = supervisor.received();
  EXPECT_EQ(command->command(), 0);
  EXPECT_EQ(command->stop_category(), 0);
  EXPECT_EQ(command->source().to_string(), "mrac-move");
  EXPECT_EQ(supervisor.count(), 1);
}

TEST(Move, ResetReachesTheSafetyCommandSubscriber) {
  const std::string dir = fresh_dir("tools_move_reset");
  const unsigned domain = test_domain_id(32);
  Probe<msg::SafetyCommand> supervisor(domain);

  const auto result =
      run({kMove, "--reset", "--domain", std::to_string(domain)}, 30s, dir + "/move.log");

  EXPECT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(wait_until([&] { return supervisor.count() > 0; }, 2s));
  EXPECT_EQ(supervisor.received()->command(), 1);
}

TEST(Move, GoalReachesThePlannerInRadians) {
  const std::string dir = fresh_dir("tools_move_goal");
  const unsigned domain = test_domain_id(33);
  Probe<msg::MotionRequest> planner(domain);

  const auto result = run({kMove, "--goal", "10,20,-30,45", "--speed", "0.5", "--no-wait",
                           "--domain", std::to_string(domain)},
                          30s, dir + "/move.log");

  EXPECT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(wait_until([&] { return planner.count() > 0; }, 2s));
  const auto request = planner.received();
  EXPECT_EQ(request->kind(), 2);
  EXPECT_NEAR(request->goal_position_rad()[2], -30.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(request->goal_position_rad()[3], 45.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(request->velocity_scale(), 0.5);
}

TEST(Move, SineUsesThePaperAmplitudeByDefault) {
  const std::string dir = fresh_dir("tools_move_sine");
  const unsigned domain = test_domain_id(34);
  Probe<msg::MotionRequest> planner(domain);

  const auto result =
      run({kMove, "--sine", "T=10", "--no-wait", "--domain", std::to_string(domain)}, 30s,
          dir + "/move.log");

  EXPECT_EQ(result.exit_code, 0) << result.output;
  ASSERT_TRUE(wait_until([&] { return planner.count() > 0; }, 2s));
  const auto request = planner.received();
  EXPECT_EQ(request->kind(), 1);
  EXPECT_DOUBLE_EQ(request->sine_period_s(), 10.0);
  EXPECT_NEAR(request->sine_amplitude_rad()[0], 30.0 * M_PI / 180.0, 1e-12);
}

TEST(Move, NothingListeningFailsClearlyWithinTheWait) {
  const std::string dir = fresh_dir("tools_move_nobody");
  const std::string domain = std::to_string(test_domain_id(35));

  const auto result =
      run({kMove, "--reset", "--wait", "1", "--domain", domain}, 20s, dir + "/move.log");

  EXPECT_EQ(result.exit_code, 1);
  EXPECT_TRUE(
      contains(result.output, "nothing subscribes to SafetyCommand on DDS domain " + domain))
      << result.output;
}

TEST(Move, AnotherSubscriberAloneIsNotADelivery) {
  // Only a recorder-like reader: the request would be acknowledged, but the supervisor never
  // got it. mrac-move fails and names the process it waited for.
  const std::string dir = fresh_dir("tools_move_recorder_only");
  const unsigned domain = test_domain_id(36);
  Probe<msg::SafetyCommand> recorder(domain, "mrac-record");

  const auto result = run({kMove, "--reset", "--wait", "1", "--domain", std::to_string(domain)},
                          20s, dir + "/move.log");

  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_TRUE(contains(result.output, "mrac-supervisor does not subscribe to SafetyCommand"))
      << result.output;
}

TEST(Move, BadArgumentsExit2WithClearMessages) {
  const std::string dir = fresh_dir("tools_move_bad");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--goal", "1,2,3"}, "--goal: '1,2,3' has 3 value(s); expected 4"},
      {{"--goal", "1,2,inf,4"}, "--goal: '1,2,inf,4': value 3: 'inf' is not a finite number"},
      {{"--stop", "--category", "3"}, "--category: 3 is out of range [0, 2]"},
      {{"--sine", "T=-2"}, "--sine: 'T=-2': T=-2 is out of range (0, 3600] s"},
      {{"--goal", "1,2,3,4", "--speed", "2"}, "--speed: 2 is out of range (0, 1]"},
      {{"--reset", "--category", "1"}, "--category goes only with --stop"},
      {{"--stop", "--hold"}, "give exactly one of --stop, --reset, --goal, --sine, --hold (got 2)"},
      {{}, "give exactly one of"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> argv{kMove};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto result = run(argv, 20s, dir + "/move.log");
    EXPECT_EQ(result.exit_code, 2) << message << "\n" << result.output;
    EXPECT_TRUE(contains(result.output, message)) << message << "\n" << result.output;
  }
}

}  // namespace
}  // namespace mrac::test
