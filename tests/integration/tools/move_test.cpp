// mrac-move: the request reaches a subscriber; with nothing listening it fails clearly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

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

// The cells of `name` in a recorder CSV file (no quoted commas in the columns read here).
std::vector<std::string> csv_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::vector<std::string> cells;
  std::string line;
  if (!std::getline(in, line)) {
    return cells;
  }
  const auto split = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream parts(text);
    for (std::string cell; std::getline(parts, cell, ',');) {
      out.push_back(cell);
    }
    return out;
  };
  const auto header = split(line);
  const auto at = std::find(header.begin(), header.end(), name) - header.begin();
  while (std::getline(in, line)) {
    const auto row = split(line);
    if (static_cast<std::size_t>(at) < row.size()) {
      cells.push_back(row[static_cast<std::size_t>(at)]);
    }
  }
  return cells;
}

// The recorder records every request: the real recorder and planner and one short-lived
// mrac-move per request (--no-wait: with no system the planner does not answer; the results are
// checked against the whole system in MoveResult.*). Before the request writers became
// TRANSIENT_LOCAL with a second recorder reader, 3 of 30 such requests were missing.
TEST(Move, TheRecorderRecordsEveryRequest) {
  const std::string dir = fresh_dir("tools_move_recorded");
  const std::string domain = std::to_string(test_domain_id(38));
  Probe<msg::SafetyCommand> supervisor(test_domain_id(38));
  auto recorder = ChildProcess::start({kBin + "/mrac-record", "--out", dir + "/rec", "--domain",
                                       domain, "--flush-interval-s", "0.2"},
                                      dir + "/record.log");
  auto planner = ChildProcess::start(
      {kBin + "/mrac-planner", "--trajectory", "hold", "--domain", domain}, dir + "/planner.log");
  constexpr int kGoals = 12;
  constexpr int kSafetyCommands = 4;
  for (int i = 0; i < kGoals; ++i) {
    const auto r =
        run({kMove, "--goal", i % 2 == 0 ? "2,0,0,0" : "1,0,0,0", "--no-wait", "--domain", domain},
            30s, dir + "/move.log");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  for (int i = 0; i < kSafetyCommands; ++i) {
    const auto r =
        run({kMove, i % 2 == 0 ? "--stop" : "--reset", "--domain", domain}, 30s, dir + "/move.log");
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(recorder.stop(), 0) << read_file(dir + "/record.log");
  planner.stop();

  const auto requests = csv_column(dir + "/rec/MotionRequest.csv", "request_id");
  EXPECT_EQ(requests.size(), static_cast<std::size_t>(kGoals)) << "MotionRequest rows recorded";
  const std::set<std::string> request_ids(requests.begin(), requests.end());
  EXPECT_EQ(request_ids.size(), requests.size()) << "a request recorded twice";
  EXPECT_EQ(csv_column(dir + "/rec/SafetyCommand.csv", "request_id").size(),
            static_cast<std::size_t>(kSafetyCommands));
  EXPECT_EQ(supervisor.count(), kSafetyCommands);
}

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
