// mrac-planner against a fake gateway and supervisor living in this test: the gateway runs in
// lock-step (JointState k is published once the setpoints for k arrived) and its joints track
// their setpoints perfectly, so every check is exact and nothing depends on timing.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "mrac/common/clock.hpp"
#include "mrac/common/units.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/dds_setup.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;
using msg::JointSetpoint;

constexpr int kJoints = 4;
constexpr double kRate_hz = 100.0;
constexpr double kPeriod_s = 1.0 / kRate_hz;
constexpr std::uint8_t kRunning = 2;
constexpr std::uint8_t kStopping = 3;
// The planner's defaults.
constexpr double kAccelerationLimit_deg_s2 = 360.0;
constexpr double kJerkLimit_deg_s3 = 3600.0;

const std::string kPlanner = std::string(MRAC_BIN_DIR) + "/mrac-planner";

/// A lock-step gateway with ideal joints, a supervisor publishing SafetyState at 50 Hz, and a
/// MotionRequest client.
class FakeGateway {
 public:
  explicit FakeGateway(unsigned domain) {
    service::CommonOptions options;
    options.root = MRAC_SOURCE_DIR;
    options.domain_id = domain;
    participant_ = std::move(service::make_participant(options, "fake-gateway").value());
    const auto loop = dds::loop_qos(std::chrono::nanoseconds(10'000'000));
    state_pub_ = std::move(dds::Publisher<msg::JointState>::create(*participant_, loop).value());
    dds::TopicQos safety_qos;
    safety_qos.preset = dds::QosPreset::kState;
    safety_qos.deadline = 100ms;
    safety_pub_ =
        std::move(dds::Publisher<msg::SafetyState>::create(*participant_, safety_qos).value());
    dds::TopicQos command_qos;
    command_qos.preset = dds::QosPreset::kCommand;
    request_pub_ =
        std::move(dds::Publisher<msg::MotionRequest>::create(*participant_, command_qos).value());
    dds::SubscriberCallbacks<JointSetpoint> callbacks;
    callbacks.on_sample = [this](const JointSetpoint& s, const dds::SampleMeta&) {
      std::lock_guard lock(mutex_);
      if (s.joint_id() >= 1 && s.joint_id() <= kJoints) {
        setpoints_[s.seq()][s.joint_id() - 1] = s;
        ++arrivals_[s.seq()][s.joint_id() - 1];
      }
    };
    setpoint_sub_ =
        std::move(dds::Subscriber<JointSetpoint>::create(*participant_, dds::watch_qos(), callbacks).value());
    safety_thread_ = std::thread([this] {
      std::uint64_t counter = 0;
      while (!quit_.load()) {
        msg::SafetyState s;
        s.counter(++counter);
        s.stamp_ns(realtime_ns());
        s.state(safety_state_.load());
        s.stop_category(s.state() == kStopping ? 1 : 255);
        safety_pub_->write(s);
        std::this_thread::sleep_for(20ms);
      }
    });
  }

  ~FakeGateway() {
    quit_.store(true);
    safety_thread_.join();
  }

  /// Waits until the planner's reader and writer matched ours.
  bool wait_for_planner(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (state_pub_->matched() > 0 && safety_pub_->matched() > 0 && request_pub_->matched() > 0 &&
          setpoint_sub_->stats().matched > 0) {
        std::this_thread::sleep_for(300ms);  // let the other side match us too
        return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  void set_safety_state(std::uint8_t state) {
    safety_state_.store(state);
    std::this_thread::sleep_for(100ms);  // RELIABLE: there well before the next cycle
  }

  void send_request(const msg::MotionRequest& request) {
    request_pub_->write(request);
    request_pub_->wait_for_acknowledgments(2000ms);
    std::this_thread::sleep_for(50ms);
  }

  /// Publishes JointState `seq` for every joint (at its setpoint `seq` when there is one, else
  /// at `initial_rad`) and waits for the setpoints of `seq + 1`. False on timeout.
  bool step(std::uint64_t seq, bool drives_enabled) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      publish_states(seq, drives_enabled);
      const auto end = std::chrono::steady_clock::now() + 400ms;
      while (std::chrono::steady_clock::now() < end) {
        if (complete(seq + 1)) {
          return true;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      // Only the very first cycle may need repeating (the planner's reader not matched yet).
    }
    return false;
  }

  /// JointState `seq` of every joint, at its setpoint `seq` when there is one, else at
  /// `initial_rad`. The same again for the same `seq` (but for the stamp): a lock-step re-send.
  void publish_states(std::uint64_t seq, bool drives_enabled) {
    for (int j = 0; j < kJoints; ++j) {
      msg::JointState s;
      s.joint_id(static_cast<std::uint32_t>(j + 1));
      s.seq(seq);
      s.stamp_ns(realtime_ns());
      s.sync_stamp_ns(s.stamp_ns());
      const auto sp = setpoint(seq, j);
      s.position_rad(sp ? sp->position_rad() : initial_rad[static_cast<std::size_t>(j)]);
      s.velocity_rad_s(sp ? sp->velocity_rad_s() : 0.0);
      s.drive_state(drives_enabled ? 4 : 1);
      s.flags(drives_enabled ? 2 : 0);
      state_pub_->write(s);
    }
  }

  /// How many setpoints `seq` of `joint` (0-3) arrived.
  int arrivals(std::uint64_t seq, int joint) {
    std::lock_guard lock(mutex_);
    const auto it = arrivals_.find(seq);
    return it == arrivals_.end() ? 0 : it->second[static_cast<std::size_t>(joint)];
  }

  std::optional<JointSetpoint> setpoint(std::uint64_t seq, int joint) {
    std::lock_guard lock(mutex_);
    const auto it = setpoints_.find(seq);
    if (it == setpoints_.end()) {
      return std::nullopt;
    }
    return it->second[static_cast<std::size_t>(joint)];
  }

  bool complete(std::uint64_t seq) {
    std::lock_guard lock(mutex_);
    const auto it = setpoints_.find(seq);
    if (it == setpoints_.end()) {
      return false;
    }
    for (const auto& s : it->second) {
      if (!s) {
        return false;
      }
    }
    return true;
  }

  std::array<double, kJoints> initial_rad = {0.002, -0.001, 0.0015, 0.0};

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Publisher<msg::JointState>> state_pub_;
  std::unique_ptr<dds::Publisher<msg::SafetyState>> safety_pub_;
  std::unique_ptr<dds::Publisher<msg::MotionRequest>> request_pub_;
  std::unique_ptr<dds::Subscriber<JointSetpoint>> setpoint_sub_;
  std::mutex mutex_;
  std::map<std::uint64_t, std::array<std::optional<JointSetpoint>, kJoints>> setpoints_;
  std::map<std::uint64_t, std::array<int, kJoints>> arrivals_;
  std::atomic<std::uint8_t> safety_state_{kRunning};
  std::atomic<bool> quit_{false};
  std::thread safety_thread_;
};

ChildProcess start_planner(unsigned domain, const std::string& log,
                           std::vector<std::string> extra) {
  std::vector<std::string> argv = {
      kPlanner, "--root", MRAC_SOURCE_DIR, "--domain", std::to_string(domain), "--rate", "100"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ChildProcess::start(argv, log);
}

double sine_deg(double t_s, double period_s) {
  return 30.0 * std::sin(2.0 * std::numbers::pi * t_s / period_s);
}

TEST(PlannerProcess, PublishesSetpointsForKAndKPlusOneOnTheSineOfCycleTime) {
  const std::string dir = scratch_dir("planner_sine");
  const unsigned domain = test_domain_id(11);
  FakeGateway gateway(domain);
  auto planner = start_planner(domain, dir + "/planner.log", {"--trajectory", "sine:T=10,A=30"});
  ASSERT_TRUE(gateway.wait_for_planner(20s)) << read_file(dir + "/planner.log");

  // Drives enabled from cycle 20 on, supervisor RUNNING throughout: seq0 = 20.
  constexpr std::uint64_t kSeq0 = 20;
  ASSERT_TRUE(gateway.step(1, false)) << read_file(dir + "/planner.log");
  EXPECT_TRUE(gateway.complete(1)) << "the first JointState is answered for k and k+1";
  for (std::uint64_t seq = 2; seq <= 320; ++seq) {
    ASSERT_TRUE(gateway.step(seq, seq >= kSeq0)) << "no setpoints for " << seq + 1;
  }

  for (std::uint64_t seq = 2; seq <= kSeq0; ++seq) {  // hold at the measured position
    for (int j = 0; j < kJoints; ++j) {
      const auto sp = gateway.setpoint(seq, j);
      EXPECT_EQ(sp->mode(), 0);
      EXPECT_EQ(sp->flags() & 1, 0);
      EXPECT_DOUBLE_EQ(sp->position_rad(), gateway.initial_rad[static_cast<std::size_t>(j)]);
    }
  }
  for (std::uint64_t seq = kSeq0 + 1; seq <= 321; ++seq) {
    const double t_s = static_cast<double>(seq - kSeq0) * kPeriod_s;
    const double omega = 2.0 * std::numbers::pi / 10.0;
    for (int j = 0; j < kJoints; ++j) {
      const auto sp = gateway.setpoint(seq, j);
      ASSERT_TRUE(sp.has_value()) << seq;
      EXPECT_EQ(sp->mode(), 1);
      EXPECT_EQ(sp->flags() & 1, 1);
      EXPECT_NEAR(deg_from_rad(sp->position_rad()), sine_deg(t_s, 10.0), 1e-9) << seq;
      EXPECT_NEAR(deg_from_rad(sp->velocity_rad_s()), 30.0 * omega * std::cos(omega * t_s), 1e-9);
      EXPECT_NEAR(deg_from_rad(sp->acceleration_rad_s2()),
                  -30.0 * omega * omega * std::sin(omega * t_s), 1e-9);
    }
  }
  const auto last = gateway.setpoint(321, 3);
  EXPECT_GT(last->writer_seq(), gateway.setpoint(320, 3)->writer_seq());
  EXPECT_GT(last->stamp_ns(), 0);

  EXPECT_EQ(planner.stop(5000ms), 0) << read_file(dir + "/planner.log");
  EXPECT_NE(read_file(dir + "/planner.log").find("seq0 = 20"), std::string::npos);
}

// The gateway's lock-step retry (docs/topics.md, "Cycle pairing"): JointState k again, after
// the planner acted on k, is answered with its setpoints k and k+1 again, the very samples
// (values, mode, flags, writer_seq) with a newer stamp, and nothing is planned anew.
TEST(PlannerProcess, AReSentJointStateIsAnsweredWithTheSameSetpointsAgain) {
  const std::string dir = scratch_dir("planner_resent_state");
  const unsigned domain = test_domain_id(16);
  FakeGateway gateway(domain);
  auto planner = start_planner(domain, dir + "/planner.log", {"--trajectory", "sine:T=10,A=30"});
  ASSERT_TRUE(gateway.wait_for_planner(20s)) << read_file(dir + "/planner.log");
  constexpr std::uint64_t kSeq = 30;
  for (std::uint64_t seq = 1; seq <= kSeq; ++seq) {
    ASSERT_TRUE(gateway.step(seq, true)) << seq << "\n" << read_file(dir + "/planner.log");
  }
  std::array<JointSetpoint, kJoints> first_k{};
  std::array<JointSetpoint, kJoints> first_k1{};
  for (int j = 0; j < kJoints; ++j) {
    ASSERT_EQ(gateway.arrivals(kSeq, j), 1) << "joint " << j + 1;
    ASSERT_EQ(gateway.arrivals(kSeq + 1, j), 1) << "joint " << j + 1;
    first_k[static_cast<std::size_t>(j)] = *gateway.setpoint(kSeq, j);
    first_k1[static_cast<std::size_t>(j)] = *gateway.setpoint(kSeq + 1, j);
  }

  gateway.publish_states(kSeq, true);
  const auto end = std::chrono::steady_clock::now() + 5s;
  const auto all_twice = [&] {
    for (int j = 0; j < kJoints; ++j) {
      if (gateway.arrivals(kSeq + 1, j) < 2) {
        return false;
      }
    }
    return true;
  };
  while (!all_twice() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(all_twice()) << read_file(dir + "/planner.log");
  std::this_thread::sleep_for(200ms);  // anything more would have arrived by now
  for (int j = 0; j < kJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    EXPECT_EQ(gateway.arrivals(kSeq, j), 2) << "joint " << j + 1;
    EXPECT_EQ(gateway.arrivals(kSeq + 1, j), 2) << "joint " << j + 1;
    EXPECT_EQ(gateway.arrivals(kSeq + 2, j), 0) << "nothing planned for a re-sent cycle";
    for (const auto& [first, seq] : {std::pair{first_k[k], kSeq}, {first_k1[k], kSeq + 1}}) {
      const auto again = gateway.setpoint(seq, j);
      ASSERT_TRUE(again.has_value());
      EXPECT_EQ(again->position_rad(), first.position_rad()) << seq;
      EXPECT_EQ(again->velocity_rad_s(), first.velocity_rad_s()) << seq;
      EXPECT_EQ(again->acceleration_rad_s2(), first.acceleration_rad_s2()) << seq;
      EXPECT_EQ(again->mode(), first.mode()) << seq;
      EXPECT_EQ(again->flags(), first.flags()) << seq;
      EXPECT_EQ(again->writer_seq(), first.writer_seq()) << seq;
      EXPECT_GT(again->stamp_ns(), first.stamp_ns()) << seq;
    }
  }
  ASSERT_TRUE(gateway.step(kSeq + 1, true)) << "the next cycle goes on as before";
  EXPECT_EQ(planner.stop(5000ms), 0);
  const std::string log = read_file(dir + "/planner.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("(\\d+) of them re-sent"))) << log;
  EXPECT_GE(std::stoi(m[1]), 2 * kJoints) << log;
}

TEST(PlannerProcess, StoppingSwitchesToAJerkLimitedControlledStopThenHold) {
  const std::string dir = scratch_dir("planner_stop");
  const unsigned domain = test_domain_id(12);
  FakeGateway gateway(domain);
  auto planner = start_planner(domain, dir + "/planner.log", {"--trajectory", "sine:T=10,A=30"});
  ASSERT_TRUE(gateway.wait_for_planner(20s)) << read_file(dir + "/planner.log");

  // seq0 = 1; at t = 5 s (seq 501) the sine crosses zero at its peak speed, 18.8°/s.
  constexpr std::uint64_t kStopSeq = 501;
  for (std::uint64_t seq = 1; seq < kStopSeq; ++seq) {
    ASSERT_TRUE(gateway.step(seq, true)) << seq << "\n" << read_file(dir + "/planner.log");
  }
  gateway.set_safety_state(kStopping);
  for (std::uint64_t seq = kStopSeq; seq < kStopSeq + 150; ++seq) {
    ASSERT_TRUE(gateway.step(seq, true)) << seq;
  }

  EXPECT_EQ(gateway.setpoint(kStopSeq, 0)->mode(), 1);
  const double measured_at_stop = gateway.setpoint(kStopSeq, 0)->position_rad();
  EXPECT_GT(std::abs(deg_from_rad(gateway.setpoint(kStopSeq, 0)->velocity_rad_s())), 18.0);
  std::uint64_t joint1_first_hold = 0;
  for (int j = 0; j < kJoints; ++j) {
    double previous_a = 0.0;
    std::uint64_t first_hold = 0;
    for (std::uint64_t seq = kStopSeq + 1; seq < kStopSeq + 150; ++seq) {
      const auto sp = gateway.setpoint(seq, j);
      ASSERT_TRUE(sp.has_value());
      const double a_deg = deg_from_rad(sp->acceleration_rad_s2());
      EXPECT_LE(std::abs(a_deg), kAccelerationLimit_deg_s2 * (1 + 1e-9)) << seq;
      EXPECT_LE(std::abs(a_deg - previous_a), kJerkLimit_deg_s3 * kPeriod_s * (1 + 1e-9)) << seq;
      previous_a = a_deg;
      if (sp->mode() == 0 && first_hold == 0) {
        first_hold = seq;
      }
      if (first_hold == 0) {
        EXPECT_EQ(sp->mode(), 3) << seq;
      } else {
        EXPECT_EQ(sp->mode(), 0) << seq;
        EXPECT_EQ(sp->velocity_rad_s(), 0.0);
      }
    }
    if (j == 0) {
      joint1_first_hold = first_hold;
    }
    EXPECT_EQ(first_hold, joint1_first_hold) << "every joint holds from the same cycle";
  }
  ASSERT_GT(joint1_first_hold, kStopSeq + 1) << "the stop takes some cycles";
  EXPECT_LT(joint1_first_hold, kStopSeq + 50) << "18.8°/s stops in 0.15 s at 360°/s², 3600°/s³";
  const double travel_deg =
      deg_from_rad(gateway.setpoint(kStopSeq + 149, 0)->position_rad() - measured_at_stop);
  EXPECT_LT(std::abs(travel_deg), 2.0);
  EXPECT_GT(std::abs(travel_deg), 0.5);  // it kept moving while decelerating

  EXPECT_EQ(planner.stop(5000ms), 0);
  EXPECT_NE(read_file(dir + "/planner.log").find("controlled stop"), std::string::npos);
}

TEST(PlannerProcess, PointToPointRequestArrivesTogetherWithinLimitsAndBadGoalsAreRejected) {
  const std::string dir = scratch_dir("planner_p2p");
  const unsigned domain = test_domain_id(13);
  FakeGateway gateway(domain);
  auto planner = start_planner(domain, dir + "/planner.log", {"--trajectory", "hold"});
  ASSERT_TRUE(gateway.wait_for_planner(20s)) << read_file(dir + "/planner.log");
  std::uint64_t seq = 1;
  for (; seq <= 10; ++seq) {
    ASSERT_TRUE(gateway.step(seq, true));
  }

  msg::MotionRequest bad;
  bad.request_id(1);
  bad.kind(2);
  bad.goal_position_rad({0.0, rad_from_deg(130.0), 0.0, 0.0});
  gateway.send_request(bad);
  ASSERT_TRUE(gateway.step(seq++, true));
  msg::MotionRequest good;
  good.request_id(2);
  good.kind(2);
  const std::array<double, kJoints> goal_deg = {20.0, -30.0, 45.0, 10.0};
  good.goal_position_rad({rad_from_deg(goal_deg[0]), rad_from_deg(goal_deg[1]),
                          rad_from_deg(goal_deg[2]), rad_from_deg(goal_deg[3])});
  good.velocity_scale(0.5);
  gateway.send_request(good);
  const std::uint64_t request_seq = seq;
  for (; seq < request_seq + 400; ++seq) {
    ASSERT_TRUE(gateway.step(seq, true)) << seq;
  }

  EXPECT_EQ(gateway.setpoint(request_seq, 1)->mode(), 0) << "the bad goal changed nothing";
  std::optional<std::uint64_t> arrival;
  for (int j = 0; j < kJoints; ++j) {
    double previous_a = 0.0;
    std::optional<std::uint64_t> joint_arrival;
    bool moved = false;
    for (std::uint64_t s = request_seq + 1; s <= seq; ++s) {
      const auto sp = gateway.setpoint(s, j);
      ASSERT_TRUE(sp.has_value());
      moved = moved || sp->mode() == 2;
      EXPECT_LE(std::abs(deg_from_rad(sp->velocity_rad_s())), 0.5 * 180.0 * (1 + 1e-9));
      const double a_deg = deg_from_rad(sp->acceleration_rad_s2());
      EXPECT_LE(std::abs(a_deg), kAccelerationLimit_deg_s2 * (1 + 1e-9));
      EXPECT_LE(std::abs(a_deg - previous_a), kJerkLimit_deg_s3 * kPeriod_s * (1 + 1e-9));
      previous_a = a_deg;
      if (!joint_arrival &&
          sp->position_rad() == rad_from_deg(goal_deg[static_cast<std::size_t>(j)])) {
        joint_arrival = s;
      }
    }
    EXPECT_TRUE(moved);
    ASSERT_TRUE(joint_arrival.has_value()) << "joint " << j + 1 << " never reached its goal";
    if (!arrival) {
      arrival = joint_arrival;
    }
    EXPECT_EQ(*joint_arrival, *arrival) << "joint " << j + 1 << " arrived at another cycle";
    const auto end = gateway.setpoint(seq, j);
    EXPECT_LT(std::abs(deg_from_rad(end->position_rad()) - goal_deg[static_cast<std::size_t>(j)]),
              0.1);
    EXPECT_EQ(end->mode(), 0);
  }

  EXPECT_EQ(planner.stop(5000ms), 0);
  const std::string log = read_file(dir + "/planner.log");
  EXPECT_NE(log.find("MotionRequest 1 (point-to-point) rejected: joint 2"), std::string::npos)
      << log;
  EXPECT_NE(log.find("130.00°"), std::string::npos) << log;
  EXPECT_NE(log.find("MotionRequest 2 (point-to-point) accepted"), std::string::npos) << log;
}

TEST(PlannerProcess, DurationHoldsTheFinalSetpointAndExitsZeroOneSecondLater) {
  const std::string dir = scratch_dir("planner_duration");
  const unsigned domain = test_domain_id(14);
  FakeGateway gateway(domain);
  auto planner = start_planner(domain, dir + "/planner.log",
                               {"--trajectory", "sine:T=4,A=30", "--duration", "1"});
  ASSERT_TRUE(gateway.wait_for_planner(20s)) << read_file(dir + "/planner.log");

  // seq0 = 1: the trajectory ends at seq 101; the planner leaves after cycle 201.
  for (std::uint64_t seq = 1; seq < 201; ++seq) {
    ASSERT_TRUE(gateway.step(seq, true)) << seq;
  }
  EXPECT_TRUE(planner.running());
  gateway.step(201, true);
  const auto code = planner.wait_for(5000ms);

  ASSERT_TRUE(code.has_value()) << "still running after the end of --duration + 1 s";
  EXPECT_EQ(*code, 0);
  EXPECT_NEAR(deg_from_rad(gateway.setpoint(100, 0)->position_rad()), sine_deg(0.99, 4.0), 1e-9);
  for (const std::uint64_t seq : {101U, 150U, 201U}) {
    const auto sp = gateway.setpoint(seq, 2);
    EXPECT_EQ(sp->mode(), 0);
    EXPECT_NEAR(deg_from_rad(sp->position_rad()), sine_deg(1.0, 4.0), 1e-9);
    EXPECT_EQ(sp->velocity_rad_s(), 0.0);
  }
}

TEST(PlannerProcess, InvalidOptionsAreClearErrorsWithExitCodeTwo) {
  const std::string dir = scratch_dir("planner_options");
  const unsigned domain = test_domain_id(15);
  const auto fast = run({kPlanner, "--root", MRAC_SOURCE_DIR, "--domain", std::to_string(domain),
                         "--trajectory", "sine:T=0.5"},
                        20s, dir + "/fast.log");
  EXPECT_EQ(fast.exit_code, 2);
  EXPECT_NE(fast.output.find("exceeds the velocity limit"), std::string::npos) << fast.output;

  const auto unknown = run({kPlanner, "--root", MRAC_SOURCE_DIR, "--trajectory", "circle"}, 20s,
                           dir + "/unknown.log");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("expected hold or sine:T=<s>[,A=<deg>]"), std::string::npos);

  const auto rate =
      run({kPlanner, "--root", MRAC_SOURCE_DIR, "--rate", "5000"}, 20s, dir + "/rate.log");
  EXPECT_EQ(rate.exit_code, 2);
  EXPECT_NE(rate.output.find("--rate"), std::string::npos);
}

}  // namespace
}  // namespace mrac::test
