// mrac-monitor live in a real terminal (tmux): every redraw erases each line, so a shorter
// text leaves no old characters behind, and no line is wider than the terminal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <regex>
#include <string>
#include <vector>

#include "process.hpp"
#include "tools_support.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kMonitor = kBin + "/mrac-monitor";
const std::string kTopicPub = kBin + "/tools_topic_pub";
const std::string kLongReason = "a long reason text that the next state replaces entirely";

struct Size {
  int columns;
  int rows;
  unsigned domain_salt;
};

/// tmux's path on $PATH, "" when it is not installed.
std::string tmux_path() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = dir + "/tmux";
    if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return {};
}

/// A private tmux server (its own socket), killed at the end of the test.
class Tmux {
 public:
  explicit Tmux(std::string dir)
      : dir_(std::move(dir)), socket_("mrac-monitor-test-" + std::to_string(::getpid())) {}
  ~Tmux() { command({"kill-server"}); }
  Tmux(const Tmux&) = delete;
  Tmux& operator=(const Tmux&) = delete;

  static bool installed() { return !tmux_path().empty(); }
  RunResult command(std::vector<std::string> args) {
    args.insert(args.begin(), {tmux_path(), "-f", "/dev/null", "-L", socket_});
    return run(args, 10s, dir_ + "/tmux.log");
  }
  std::vector<std::string> capture() {
    const RunResult result = command({"capture-pane", "-p", "-t", "monitor"});
    std::vector<std::string> lines;
    std::istringstream in(result.output);
    for (std::string line; std::getline(in, line);) {
      lines.push_back(line);
    }
    return lines;
  }

 private:
  std::string dir_;
  std::string socket_;
};

bool any_line_contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& line : lines) {
    if (contains(line, part)) {
      return true;
    }
  }
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) {
    text += line + "|\n";
  }
  return text;
}

// Every row is one of the view's lines, cut to the terminal: a wrapped line would start a row
// with the middle of a line.
void expect_fits(const std::vector<std::string>& lines, const Size& size) {
  static const std::vector<std::string> kStarts = {
      "mrac-monitor", "joint ", "    k1", "safety: ", "  stop ", "gateway: ", "  drive "};
  int joint_rows = 0;
  for (const auto& line : lines) {
    EXPECT_LT(line.size(), static_cast<std::size_t>(size.columns)) << line;
    if (line.empty()) {
      continue;
    }
    bool known = false;
    for (const auto& start : kStarts) {
      known = known || line.starts_with(start);
    }
    EXPECT_TRUE(known) << "a wrapped or foreign row: '" << line << "'\n" << joined(lines);
    joint_rows += line.starts_with("joint ") ? 1 : 0;
  }
  EXPECT_EQ(joint_rows, 4) << joined(lines);
}

class MonitorTerminal : public ::testing::TestWithParam<Size> {};

TEST_P(MonitorTerminal, AStateChangeToAShorterTextLeavesNothingBehindAndNoLineWraps) {
  if (!Tmux::installed()) {
    GTEST_SKIP() << "tmux is not installed (apt-get install tmux; deploy/lib/setup.sh lists it)";
  }
  const Size size = GetParam();
  const std::string dir = fresh_dir("tools_monitor_tmux_" + std::to_string(size.columns));
  const std::string domain = std::to_string(test_domain_id(size.domain_salt));
  auto before = ChildProcess::start(
      {kTopicPub, "--topics",
       "SafetyState,JointState,JointSetpoint,JointCommand,ControllerStatus,GatewayStatus",
       "--count", "0", "--rate-hz", "20", "--state", "3", "--position-deg", "-123.456", "--reason",
       kLongReason, "--domain", domain},
      dir + "/pub_before.log");
  Tmux tmux(dir);
  ASSERT_EQ(
      tmux.command({"new-session", "-d", "-s", "monitor", "-x", std::to_string(size.columns), "-y",
                    std::to_string(size.rows), kMonitor + " --refresh-hz 10 --domain " + domain})
          .exit_code,
      0)
      << read_file(dir + "/tmux.log");

  std::vector<std::string> screen;
  ASSERT_TRUE(wait_until(
      [&] {
        screen = tmux.capture();
        return any_line_contains(screen, "safety: STOPPING") &&
               any_line_contains(screen, "-123.456") && any_line_contains(screen, "gateway: seq");
      },
      20s))
      << joined(screen);
  expect_fits(screen, size);
  if (size.columns >= 200) {
    EXPECT_TRUE(any_line_contains(screen, kLongReason)) << joined(screen);
    EXPECT_TRUE(any_line_contains(screen, "  held setpoints 0")) << joined(screen);
  }

  // STOPPING -> RUNNING, the reason shorter, the position shorter, the gateway gone stale.
  EXPECT_EQ(before.stop(), 0) << read_file(dir + "/pub_before.log");
  auto after = ChildProcess::start(
      {kTopicPub, "--topics", "SafetyState,JointState,JointSetpoint", "--count", "0", "--rate-hz",
       "20", "--state", "2", "--position-deg", "1.5", "--reason", "ok", "--domain", domain},
      dir + "/pub_after.log");
  ASSERT_TRUE(wait_until(
      [&] {
        screen = tmux.capture();
        return any_line_contains(screen, "safety: RUNNING") &&
               any_line_contains(screen, "  theta     1.500 deg") &&
               any_line_contains(screen, "(stale");
      },
      20s))
      << joined(screen);
  screen = tmux.capture();
  expect_fits(screen, size);
  EXPECT_FALSE(any_line_contains(screen, "STOPPING")) << joined(screen);
  EXPECT_FALSE(any_line_contains(screen, "braking")) << joined(screen);
  EXPECT_FALSE(any_line_contains(screen, "long reason")) << joined(screen);
  EXPECT_FALSE(any_line_contains(screen, "123.456")) << joined(screen);
  // The publisher that changed the state is a new writer: the monitor shows it as a restart.
  const std::regex safety_line(
      "safety: RUNNING(  supervisor restarted [0-9]+x, [0-9]+ s ago)?"
      "(  planner restarted [0-9]+x, [0-9]+ s ago)?");
  bool safety_line_exact = false;
  for (const auto& line : screen) {
    safety_line_exact = safety_line_exact || std::regex_match(line, safety_line);
  }
  EXPECT_TRUE(safety_line_exact) << joined(screen);
  EXPECT_TRUE(any_line_contains(screen, "reason 0: ok")) << joined(screen);
  EXPECT_EQ(after.stop(), 0) << read_file(dir + "/pub_after.log");
}

INSTANTIATE_TEST_SUITE_P(Sizes, MonitorTerminal,
                         ::testing::Values(Size{80, 24, 24}, Size{200, 50, 25}),
                         [](const ::testing::TestParamInfo<Size>& param_info) {
                           return std::to_string(param_info.param.columns) + "x" +
                                  std::to_string(param_info.param.rows);
                         });

}  // namespace
}  // namespace mrac::test
