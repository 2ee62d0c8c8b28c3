// mrac-cyclone-peer: a Cyclone DDS participant (types from idl/ by Cyclone's idlc) that joins a
// running mrac-arm system as a foreign DDS implementation would (docs/topics.md). Each command prints
// what it saw, one `key: value` line per finding, and exits 0 only when its checks passed:
//   observe --seconds S --rate-hz R   read every loop/status/state topic, check the values
//   move --goal-rad a,b,c,d           write a point-to-point MotionRequest, wait for it done
//   safety --command stop|reset --expect STATE[,STATE]   write a SafetyCommand, wait for it
//   ros2-joint-states --seconds S --rate-hz R   read rt/joint_states (ROS 2 sensor_msgs,
//                                     from mrac-ros2-bridge) and compare it with JointState
//   probe --seconds S                 report matches of a SafetyCommand writer / SafetyState
//                                     reader and whether a written stop is acknowledged
// Common: --domain D --cyclone-config FILE (CYCLONEDDS_URI), --timeout-s T, and
// --wait-state STATE[,STATE]: first wait (bounded) until SafetyState is in one of them.
#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern "C" {
#include "ControllerStatus.h"
#include "GatewayStatus.h"
#include "JointCommand.h"
#include "JointSetpoint.h"
#include "JointState.h"
#include "MotionRequest.h"
#include "MotionResult.h"
#include "SafetyCommand.h"
#include "SafetyState.h"
#include "mrac_msgs_dds.h"
#include "sensor_msgs_JointState.h"
}

namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  std::string command;
  std::map<std::string, std::string> options;
  std::string get(const std::string& key, const std::string& fallback = {}) const {
    const auto it = options.find(key);
    return it == options.end() ? fallback : it->second;
  }
  double number(const std::string& key, double fallback) const {
    const auto it = options.find(key);
    return it == options.end() ? fallback : std::strtod(it->second.c_str(), nullptr);
  }
};

bool failed = false;

void fail(const std::string& what) {
  std::printf("FAIL: %s\n", what.c_str());
  failed = true;
}

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const char* state_name(unsigned state) {
  static constexpr std::array<const char*, 6> kNames = {"INIT",     "READY",   "RUNNING",
                                                        "STOPPING", "STOPPED", "FAULT"};
  return state < kNames.size() ? kNames[state] : "?";
}

dds_qos_t* qos(bool reliable, bool transient_local, int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q,
                      transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  return q;
}

dds_entity_t topic(dds_entity_t participant, const dds_topic_descriptor_t& desc, const char* name) {
  const dds_entity_t t = dds_create_topic(participant, &desc, name, nullptr, nullptr);
  if (t < 0) {
    std::printf("FAIL: dds_create_topic %s: %s\n", name, dds_strretcode(t));
    std::exit(2);
  }
  return t;
}

dds_entity_t reader(dds_entity_t participant, const dds_topic_descriptor_t& desc, const char* name,
                    bool reliable, bool transient_local, int depth) {
  dds_qos_t* q = qos(reliable, transient_local, depth);
  const dds_entity_t r = dds_create_reader(participant, topic(participant, desc, name), q, nullptr);
  dds_delete_qos(q);
  if (r < 0) {
    std::printf("FAIL: dds_create_reader %s: %s\n", name, dds_strretcode(r));
    std::exit(2);
  }
  return r;
}

dds_entity_t writer(dds_entity_t participant, const dds_topic_descriptor_t& desc,
                    const char* name) {
  // Our command_writer preset: reliable, volatile, keep last 8.
  dds_qos_t* q = qos(true, false, 8);
  const dds_entity_t w = dds_create_writer(participant, topic(participant, desc, name), q, nullptr);
  dds_delete_qos(q);
  if (w < 0) {
    std::printf("FAIL: dds_create_writer %s: %s\n", name, dds_strretcode(w));
    std::exit(2);
  }
  return w;
}

/// Takes every available sample of `r` and hands each valid one to `on_sample`.
template <class T, class F>
void take_all(dds_entity_t r, F&& on_sample) {
  constexpr int kBatch = 64;
  std::array<void*, kBatch> buffers{};
  std::array<dds_sample_info_t, kBatch> infos{};
  for (;;) {
    buffers.fill(nullptr);
    const dds_return_t n = dds_take(r, buffers.data(), infos.data(), kBatch, kBatch);
    if (n <= 0) {
      return;
    }
    for (int i = 0; i < n; ++i) {
      if (infos[static_cast<std::size_t>(i)].valid_data) {
        on_sample(*static_cast<const T*>(buffers[static_cast<std::size_t>(i)]));
      }
    }
    dds_return_loan(r, buffers.data(), n);
  }
}

std::uint32_t publication_matches(dds_entity_t w) {
  dds_publication_matched_status_t status{};
  dds_get_publication_matched_status(w, &status);
  return status.current_count;
}

std::uint32_t subscription_matches(dds_entity_t r) {
  dds_subscription_matched_status_t status{};
  dds_get_subscription_matched_status(r, &status);
  return status.current_count;
}

bool wait_for(double timeout_s, auto&& done) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (done()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

/// Per-key sample statistics of one topic: count, first/last arrival, order, finiteness.
struct TopicCheck {
  TopicCheck(std::string topic, double lowest_hz, double highest_hz, std::set<std::uint32_t> keys)
      : name(std::move(topic)),
        min_hz(lowest_hz),
        max_hz(highest_hz),
        expected_keys(std::move(keys)) {}
  std::string name;
  double min_hz = 0;  // per key
  double max_hz = 0;
  std::set<std::uint32_t> expected_keys;
  std::map<std::uint32_t, std::uint64_t> count, last_seq;
  std::map<std::uint32_t, Clock::time_point> first, last;
  std::uint64_t bad_key = 0, non_finite = 0, not_increasing = 0;
  bool allow_repeats = false;  // seq may repeat, but never go back

  void add(std::uint32_t key, std::uint64_t seq, bool finite) {
    if (!expected_keys.contains(key)) {
      ++bad_key;
      return;
    }
    const auto now = Clock::now();
    if (count[key]++ == 0) {
      first[key] = now;
    } else if (seq < last_seq[key] || (!allow_repeats && seq == last_seq[key])) {
      ++not_increasing;
    }
    last_seq[key] = seq;
    last[key] = now;
    non_finite += finite ? 0 : 1;
  }

  void report() const {
    std::ostringstream rates;
    for (const auto key : expected_keys) {
      const auto it = count.find(key);
      const std::uint64_t n = it == count.end() ? 0 : it->second;
      double hz = 0;
      if (n > 1) {
        hz = static_cast<double>(n - 1) /
             std::chrono::duration<double>(last.at(key) - first.at(key)).count();
      }
      rates << " " << key << "=" << hz;
      if (n < 2) {
        fail(name + " key " + std::to_string(key) + ": " + std::to_string(n) + " samples");
      } else if (hz < min_hz || hz > max_hz) {
        fail(name + " key " + std::to_string(key) + ": " + std::to_string(hz) + " Hz, not in [" +
             std::to_string(min_hz) + ", " + std::to_string(max_hz) + "]");
      }
    }
    std::printf("%s: rate_hz%s bad_key %llu non_finite %llu not_increasing %llu\n", name.c_str(),
                rates.str().c_str(), static_cast<unsigned long long>(bad_key),
                static_cast<unsigned long long>(non_finite),
                static_cast<unsigned long long>(not_increasing));
    if (bad_key + non_finite + not_increasing > 0) {
      fail(name + ": bad samples");
    }
  }
};

bool all_finite(std::initializer_list<double> values) {
  for (const double v : values) {
    if (!std::isfinite(v)) {
      return false;
    }
  }
  return true;
}

void observe(dds_entity_t pp, const Args& args) {
  const double seconds = args.number("seconds", 5);
  const double rate_hz = args.number("rate-hz", 100);
  const std::set<std::uint32_t> joints{1, 2, 3, 4};
  const std::set<std::uint32_t> single{0};
  const auto rs = reader(pp, mrac_msg_JointState_desc, "JointState", false, false, 256);
  // JointCommand is EXCLUSIVE ownership (hot standby, docs/topics.md): a SHARED reader would
  // match none of our writers.
  dds_qos_t* command_qos = qos(false, false, 256);
  dds_qset_ownership(command_qos, DDS_OWNERSHIP_EXCLUSIVE);
  const auto rc = dds_create_reader(
      pp, topic(pp, mrac_msg_JointCommand_desc, "JointCommand"), command_qos, nullptr);
  dds_delete_qos(command_qos);
  if (rc < 0) {
    std::printf("FAIL: dds_create_reader JointCommand: %s\n", dds_strretcode(rc));
    std::exit(2);
  }
  const auto rp = reader(pp, mrac_msg_JointSetpoint_desc, "JointSetpoint", false, false, 256);
  const auto rcs = reader(pp, mrac_msg_ControllerStatus_desc, "ControllerStatus", false, false, 64);
  const auto rss = reader(pp, mrac_msg_SafetyState_desc, "SafetyState", true, true, 64);
  const auto rgs = reader(pp, mrac_msg_GatewayStatus_desc, "GatewayStatus", false, false, 64);
  // Configured rates, within 10 % (loop), 20 % (status). SafetyState: 50 Hz on the
  // supervisor's loop tick (10 ms at 100 Hz), so every 20 or 30 ms, and on every change.
  TopicCheck state{"JointState", 0.9 * rate_hz, 1.1 * rate_hz, joints};
  TopicCheck command{"JointCommand", 0.9 * rate_hz, 1.1 * rate_hz, joints};
  TopicCheck setpoint{"JointSetpoint", 0.9 * rate_hz, 1.1 * rate_hz, joints};
  TopicCheck controller{"ControllerStatus", 16, 24, joints};
  TopicCheck safety{"SafetyState", 30, 55, single};
  TopicCheck gateway{"GatewayStatus", 8, 12, single};
  std::uint64_t bad_drive_ids = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    take_all<mrac_msg_JointState>(rs, [&](const auto& s) {
      state.add(s.joint_id, s.seq,
                all_finite({s.position_rad, s.velocity_rad_s, s.applied_voltage_v, s.current_a}));
    });
    take_all<mrac_msg_JointCommand>(
        rc, [&](const auto& s) { command.add(s.joint_id, s.seq, all_finite({s.voltage_v})); });
    take_all<mrac_msg_JointSetpoint>(rp, [&](const auto& s) {
      setpoint.add(s.joint_id, s.seq,
                   all_finite({s.position_rad, s.velocity_rad_s, s.acceleration_rad_s2}));
    });
    take_all<mrac_msg_ControllerStatus>(rcs, [&](const auto& s) {
      controller.add(s.joint_id, s.writer_seq,
                     all_finite({s.k1, s.k2, s.phi, s.disturbance_estimate_v,
                                 s.reference_position_rad, s.reference_velocity_rad_s,
                                 s.setpoint_position_rad, s.tracking_error_rad, s.voltage_v}));
    });
    take_all<mrac_msg_SafetyState>(rss,
                                   [&](const auto& s) { safety.add(0, s.counter, s.state <= 5); });
    take_all<mrac_msg_GatewayStatus>(rgs, [&](const auto& s) {
      gateway.add(0, s.seq, true);
      for (std::uint32_t j = 0; j < 4; ++j) {
        bad_drive_ids += s.drives[j].joint_id == j + 1 ? 0 : 1;
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  for (const auto* check : {&state, &command, &setpoint, &controller, &safety, &gateway}) {
    check->report();
  }
  std::printf("GatewayStatus drive joint ids wrong: %llu\n",
              static_cast<unsigned long long>(bad_drive_ids));
  if (bad_drive_ids > 0) {
    fail("GatewayStatus drives[i].joint_id is not i + 1");
  }
}

/// The latest SafetyState state seen by `r` after `timeout_s` or once it is in `wanted`.
int wait_for_state(dds_entity_t r, const std::set<int>& wanted, double timeout_s) {
  int last = -1;
  wait_for(timeout_s, [&] {
    take_all<mrac_msg_SafetyState>(r, [&](const auto& s) { last = s.state; });
    return wanted.contains(last);
  });
  return last;
}

std::set<int> parse_states(const std::string& list) {
  std::set<int> out;
  std::istringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    for (int s = 0; s < 6; ++s) {
      if (name == state_name(static_cast<unsigned>(s))) {
        out.insert(s);
      }
    }
  }
  return out;
}

bool write_and_wait_for_ack(dds_entity_t w, const void* sample, const char* what,
                            double timeout_s, unsigned min_readers = 1) {
  if (!wait_for(timeout_s, [&] { return publication_matches(w) >= min_readers; })) {
    fail(std::string(what) + " writer matched " + std::to_string(publication_matches(w)) +
         " readers, fewer than " + std::to_string(min_readers));
    return false;
  }
  // The command is volatile: a reader that matches after the write never gets it. Several of
  // ours read it (supervisor, gateway, recorder) and the first match may be any of them, so
  // wait until no further reader matched for 500 ms (as mrac-move does).
  auto count = publication_matches(w);
  auto quiet_since = std::chrono::steady_clock::now();
  const auto settle_until =
      quiet_since + std::chrono::milliseconds(static_cast<int>(timeout_s * 1000.0));
  while (std::chrono::steady_clock::now() - quiet_since < std::chrono::milliseconds(500) &&
         std::chrono::steady_clock::now() < settle_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (const auto now = publication_matches(w); now != count) {
      count = now;
      quiet_since = std::chrono::steady_clock::now();
    }
  }
  std::printf("%s writer matched readers: %u\n", what, publication_matches(w));
  if (const dds_return_t rc = dds_write(w, sample); rc != DDS_RETCODE_OK) {
    fail(std::string("dds_write ") + what + ": " + dds_strretcode(rc));
    return false;
  }
  const dds_return_t acked = dds_wait_for_acks(w, DDS_SECS(5));
  std::printf("%s acknowledged by every matched reader: %s\n", what,
              acked == DDS_RETCODE_OK ? "yes" : dds_strretcode(acked));
  if (acked != DDS_RETCODE_OK) {
    fail(std::string(what) + " was not acknowledged");
    return false;
  }
  return true;
}

void safety(dds_entity_t pp, const Args& args) {
  const double timeout_s = args.number("timeout-s", 10);
  const auto states = reader(pp, mrac_msg_SafetyState_desc, "SafetyState", true, true, 8);
  const auto w = writer(pp, mrac_msg_SafetyCommand_desc, "SafetyCommand");
  const std::string command = args.get("command");
  mrac_msg_SafetyCommand c{};
  c.request_id = static_cast<std::uint64_t>(realtime_ns());
  c.stamp_ns = realtime_ns();
  c.command = command == "reset" ? 1 : 0;
  c.stop_category = static_cast<std::uint8_t>(args.number("category", 1));
  std::snprintf(c.source, sizeof(c.source), "%s", "mrac-cyclone-peer");
  if (command != "stop" && command != "reset") {
    fail("--command must be stop or reset");
    return;
  }
  const auto sent = Clock::now();
  // --min-readers: the system's readers of the command (supervisor, gateway, recorder); their
  // matches may come more than the settle time apart.
  const auto min_readers = static_cast<unsigned>(args.number("min-readers", 1));
  if (!write_and_wait_for_ack(w, &c, "SafetyCommand", timeout_s, min_readers)) {
    return;
  }
  const auto wanted = parse_states(args.get("expect"));
  const int s = wait_for_state(states, wanted, timeout_s);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
  std::printf("state after %s: %s (%.0f ms)\n", command.c_str(),
              s < 0 ? "none" : state_name(static_cast<unsigned>(s)), ms);
  if (!wanted.contains(s)) {
    fail("the supervisor did not reach " + args.get("expect") + " after the " + command);
  }
}

void move(dds_entity_t pp, const Args& args) {
  const double timeout_s = args.number("timeout-s", 20);
  const double tolerance_rad = args.number("tolerance-rad", 0.02);
  std::array<double, 4> goal{};
  std::istringstream in(args.get("goal-rad"));
  for (auto& g : goal) {
    std::string item;
    std::getline(in, item, ',');
    g = std::strtod(item.c_str(), nullptr);
  }
  // Transient local, like the result preset: our reader may match the planner's writer before
  // the writer matches it, and an answer written in between reaches it only from the history.
  const auto results = reader(pp, mrac_msg_MotionResult_desc, "MotionResult", true, true, 16);
  const auto states = reader(pp, mrac_msg_JointState_desc, "JointState", false, false, 64);
  // --via-ros2 1: as a ROS 2 node would, on rt/mrac/motion_request (mrac-ros2-bridge forwards).
  const bool via_ros2 = args.get("via-ros2") == "1";
  const auto w = via_ros2
                     ? writer(pp, mrac_msgs_msg_dds__MotionRequest__desc, "rt/mrac/motion_request")
                     : writer(pp, mrac_msg_MotionRequest_desc, "MotionRequest");
  if (!wait_for(timeout_s, [&] { return subscription_matches(results) > 0; })) {
    fail("MotionResult reader matched no writer");
    return;
  }
  mrac_msg_MotionRequest r{};
  r.request_id = static_cast<std::uint64_t>(args.number("request-id", 7001));
  r.stamp_ns = realtime_ns();
  r.kind = 2;
  r.velocity_scale = 0.5;
  for (std::size_t j = 0; j < 4; ++j) {
    r.goal_position_rad[j] = goal[j];
  }
  static_assert(sizeof(mrac_msgs_msg_dds__MotionRequest_) == sizeof(mrac_msg_MotionRequest));
  mrac_msgs_msg_dds__MotionRequest_ ros{};
  std::memcpy(&ros, &r, sizeof(ros));  // the same fields in the same order (idl/ros2/)
  if (!write_and_wait_for_ack(w, via_ros2 ? static_cast<const void*>(&ros) : &r,
                              via_ros2 ? "rt/mrac/motion_request" : "MotionRequest", timeout_s)) {
    return;
  }
  int status = -1;
  bool accepted = false;
  wait_for(timeout_s, [&] {
    take_all<mrac_msg_MotionResult>(results, [&](const auto& m) {
      if (m.request_id == r.request_id) {
        status = m.status;
        accepted |= m.status == 0;
        std::printf("MotionResult status %d duration_s %.3f reason '%s'\n", m.status, m.duration_s,
                    m.reason);
      }
    });
    return status >= 1;
  });
  if (!accepted || status != 2) {
    fail("the planner did not accept and finish the move (last status " + std::to_string(status) +
         ")");
  }
  // The planner's "done" is the end of its trajectory; the arm settles after it.
  std::array<double, 4> final_rad{NAN, NAN, NAN, NAN};
  const auto done_at = Clock::now();
  const auto on_goal = [&] {
    for (std::size_t j = 0; j < 4; ++j) {
      if (!(std::abs(final_rad[j] - goal[j]) <= tolerance_rad)) {
        return false;
      }
    }
    return true;
  };
  // Settled: every joint within the tolerance for 0.5 s without a break.
  bool was_on_goal = false;
  Clock::time_point on_goal_since{};
  const bool settled = wait_for(args.number("settle-s", 8), [&] {
    take_all<mrac_msg_JointState>(states, [&](const auto& s) {
      if (s.joint_id >= 1 && s.joint_id <= 4) {
        final_rad[s.joint_id - 1] = s.position_rad;
      }
    });
    const bool now_on_goal = on_goal();
    if (now_on_goal && !was_on_goal) {
      on_goal_since = Clock::now();
    }
    was_on_goal = now_on_goal;
    return was_on_goal && Clock::now() - on_goal_since >= std::chrono::milliseconds(500);
  });
  std::printf("settled on the goal within %.3f rad for 0.5 s: %s, %.2f s after done\n",
              tolerance_rad, settled ? "yes" : "no",
              std::chrono::duration<double>(Clock::now() - done_at).count());
  for (std::size_t j = 0; j < 4; ++j) {
    std::printf("joint %zu final position_rad %.4f goal %.4f\n", j + 1, final_rad[j], goal[j]);
  }
  if (!settled) {
    fail("the arm did not end on the goal");
  }
}

void ros2_joint_states(dds_entity_t pp, const Args& args) {
  const double seconds = args.number("seconds", 4);
  const double rate_hz = args.number("rate-hz", 50);
  // As rmw_cyclonedds would subscribe to /joint_states: reliable, volatile.
  const auto ros =
      reader(pp, sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", true, false, 64);
  const auto states = reader(pp, mrac_msg_JointState_desc, "JointState", false, false, 256);
  const auto per_joint =
      reader(pp, mrac_msgs_msg_dds__JointState__desc, "rt/mrac/joint_states", true, false, 256);
  TopicCheck mrac_msgs_check{"rt/mrac/joint_states", 0.8 * rate_hz, 1.2 * rate_hz, {1, 2, 3, 4}};
  mrac_msgs_check.allow_repeats = true;  // the bridge resends a joint's latest if no new one came
  std::array<double, 4> mrac_rad{NAN, NAN, NAN, NAN};
  std::uint64_t messages = 0, bad = 0;
  double max_difference_rad = 0;
  Clock::time_point first{}, last{};
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    take_all<mrac_msg_JointState>(states, [&](const auto& s) {
      if (s.joint_id >= 1 && s.joint_id <= 4) {
        mrac_rad[s.joint_id - 1] = s.position_rad;
      }
    });
    take_all<mrac_msgs_msg_dds__JointState_>(per_joint, [&](const auto& m) {
      mrac_msgs_check.add(m.joint_id, m.seq, all_finite({m.position_rad, m.velocity_rad_s}));
    });
    take_all<sensor_msgs_msg_dds__JointState_>(ros, [&](const auto& m) {
      const auto now = Clock::now();
      if (messages++ == 0) {
        first = now;
      }
      last = now;
      bool ok = m.name._length == 4 && m.position._length == 4 && m.velocity._length == 4 &&
                m.header.stamp.sec > 0;
      for (std::uint32_t j = 0; ok && j < 4; ++j) {
        ok = std::string(m.name._buffer[j]) == "joint" + std::to_string(j + 1) &&
             std::isfinite(m.position._buffer[j]) && std::isfinite(m.velocity._buffer[j]);
        if (ok && std::isfinite(mrac_rad[j])) {
          max_difference_rad =
              std::max(max_difference_rad, std::abs(m.position._buffer[j] - mrac_rad[j]));
        }
      }
      bad += ok ? 0 : 1;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const double hz = messages > 1 ? static_cast<double>(messages - 1) /
                                       std::chrono::duration<double>(last - first).count()
                                 : 0.0;
  std::printf(
      "rt/joint_states: %llu messages, %.2f Hz, bad %llu, max |position - JointState| "
      "%.4f rad\n",
      static_cast<unsigned long long>(messages), hz, static_cast<unsigned long long>(bad),
      max_difference_rad);
  if (messages < 2 || std::abs(hz - rate_hz) > 0.2 * rate_hz) {
    fail("rt/joint_states rate");
  }
  mrac_msgs_check.report();
  if (bad > 0) {
    fail("rt/joint_states: bad messages");
  }
  if (!(max_difference_rad < 0.05)) {
    fail("rt/joint_states positions differ from JointState");
  }
}

void probe(dds_entity_t pp, const Args& args) {
  const double seconds = args.number("seconds", 3);
  const auto states = reader(pp, mrac_msg_SafetyState_desc, "SafetyState", true, true, 8);
  const auto w = writer(pp, mrac_msg_SafetyCommand_desc, "SafetyCommand");
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::uint64_t samples = 0;
  take_all<mrac_msg_SafetyState>(states, [&](const auto&) { ++samples; });
  std::printf("SafetyState reader matched writers: %u samples: %llu\n",
              subscription_matches(states), static_cast<unsigned long long>(samples));
  const std::uint32_t matched = publication_matches(w);
  std::printf("SafetyCommand writer matched readers: %u\n", matched);
  if (matched == 0) {
    return;
  }
  // Matched: a stop written now must be acknowledged, or the match is a lie.
  mrac_msg_SafetyCommand c{};
  c.request_id = 1;
  c.stamp_ns = realtime_ns();
  c.command = 0;
  c.stop_category = 1;
  std::snprintf(c.source, sizeof(c.source), "%s", "mrac-cyclone-peer");
  dds_write(w, &c);
  const dds_return_t acked = dds_wait_for_acks(w, DDS_SECS(3));
  std::printf("SafetyCommand acknowledged: %s\n", acked == DDS_RETCODE_OK ? "yes" : "no");
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (argc < 2) {
    std::fprintf(stderr, "usage: mrac-cyclone-peer observe|move|safety|probe [--key value]...\n");
    return 2;
  }
  args.command = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strncmp(argv[i], "--", 2) != 0) {
      std::fprintf(stderr, "mrac-cyclone-peer: expected --key value, got '%s'\n", argv[i]);
      return 2;
    }
    args.options[argv[i] + 2] = argv[i + 1];
  }
  if (const auto config = args.get("cyclone-config"); !config.empty()) {
    setenv("CYCLONEDDS_URI", ("file://" + config).c_str(), 1);
  }
  const auto domain = static_cast<dds_domainid_t>(args.number("domain", 0));
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  if (pp < 0) {
    std::printf("FAIL: dds_create_participant: %s\n", dds_strretcode(pp));
    return 2;
  }
  if (const auto before = args.get("wait-state"); !before.empty()) {
    const auto states = reader(pp, mrac_msg_SafetyState_desc, "SafetyState", true, true, 8);
    const int s = wait_for_state(states, parse_states(before), args.number("timeout-s", 10));
    std::printf("state before: %s\n", s < 0 ? "none" : state_name(static_cast<unsigned>(s)));
    if (!parse_states(before).contains(s)) {
      std::printf("FAIL: the system did not reach %s\n", before.c_str());
      dds_delete(pp);
      return 1;
    }
    dds_delete(states);
  }
  if (args.command == "observe") {
    observe(pp, args);
  } else if (args.command == "move") {
    move(pp, args);
  } else if (args.command == "safety") {
    safety(pp, args);
  } else if (args.command == "ros2-joint-states") {
    ros2_joint_states(pp, args);
  } else if (args.command == "probe") {
    probe(pp, args);
  } else {
    std::printf("FAIL: unknown command '%s'\n", args.command.c_str());
    failed = true;
  }
  dds_delete(pp);
  std::fflush(stdout);
  return failed ? 1 : 0;
}
