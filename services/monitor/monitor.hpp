#pragma once
// The monitor node: readers on every joint topic, SafetyState and GatewayStatus; the
// listeners fold samples into a View under a mutex (not a real-time process); the main
// thread renders copies of it.
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

#include "mrac/common/error.hpp"
#include "mrac/dds/participant.hpp"
#include "mrac/dds/subscriber.hpp"
#include "view.hpp"

namespace mrac::monitor {

struct MonitorOptions {
  bool once = false;
  double discovery_timeout_s = 5.0;  ///< --once: print after this at the latest
  double refresh_hz = 4.0;           ///< live mode
  bool json = false;                 ///< one JSON object per snapshot, a line each
};

struct TerminalSize {
  std::size_t columns = 80;
  std::size_t rows = 24;
};

/// The size of the terminal `out` writes to (TIOCGWINSZ), else $COLUMNS/$LINES, else 80x24.
TerminalSize terminal_size(std::FILE* out);

/// A live redraw of `text` (lines no wider than the terminal): cursor home, every line erased
/// to its end, at most `rows` - 1 lines, the rest of the screen cleared.
std::string terminal_frame(const std::string& text, std::size_t rows);

class Monitor {
 public:
  /// Creates the readers on `participant` (which must outlive the monitor).
  static Result<std::unique_ptr<Monitor>> create(dds::Participant& participant,
                                                 const MonitorOptions& options);
  ~Monitor();
  Monitor(const Monitor&) = delete;
  Monitor& operator=(const Monitor&) = delete;

  /// --once: waits for every topic (or the discovery timeout) and prints one snapshot.
  /// Live: redraws until SIGINT/SIGTERM. Returns the exit code.
  int run(std::FILE* out);

  View snapshot() const;

 private:
  Monitor(MonitorOptions options, std::uint32_t domain_id);
  JointView* joint(std::uint32_t joint_id);

  void on_state(const msg::JointState& s, const dds::SampleMeta& meta);
  void on_setpoint(const msg::JointSetpoint& s, const dds::SampleMeta& meta);
  void on_command(const msg::JointCommand& s, const dds::SampleMeta& meta);
  void on_status(const msg::ControllerStatus& s, const dds::SampleMeta& meta);
  void on_safety(const msg::SafetyState& s, const dds::SampleMeta& meta);
  void on_gateway(const msg::GatewayStatus& s, const dds::SampleMeta& meta);

  // JointState sync stamps by seq, to pair each command with its cycle.
  static constexpr std::size_t kSyncRing = 256;
  struct SyncStamp {
    std::uint64_t seq = 0;
    std::int64_t sync_stamp_ns = 0;
  };

  MonitorOptions options_;
  mutable std::mutex mutex_;
  View view_;
  std::array<std::array<SyncStamp, kSyncRing>, kJoints> sync_stamps_{};

  std::unique_ptr<dds::Subscriber<msg::JointState>> state_reader_;
  std::unique_ptr<dds::Subscriber<msg::JointSetpoint>> setpoint_reader_;
  std::unique_ptr<dds::Subscriber<msg::JointCommand>> command_reader_;
  std::unique_ptr<dds::Subscriber<msg::ControllerStatus>> status_reader_;
  std::unique_ptr<dds::Subscriber<msg::SafetyState>> safety_reader_;
  std::unique_ptr<dds::Subscriber<msg::GatewayStatus>> gateway_reader_;
};

}  // namespace mrac::monitor
