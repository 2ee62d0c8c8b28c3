// A SIGKILLed Fast DDS participant leaves its /dev/shm segment and port behind; the cleaner
// removes exactly those, and a launch whose child was SIGKILLed leaves none of the child's.
// Only this test's own files are counted: other systems run on this machine at the same time.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "mrac/dds/shm_segments.hpp"
#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kPeer = std::string(MRAC_BIN_DIR) + "/dds_peer";

/// A dds_peer subscriber (a participant with the project's profile) that waits long enough.
std::vector<std::string> peer_argv(unsigned domain) {
  return {kPeer, "--role", "sub", "--count", "1000000", "--timeout-s", "60",
          "--domain", std::to_string(domain)};
}

/// Every existing SHM file (segment, ports, locks, mutexes) whose lock `pid` holds, waiting up
/// to 15 s for the participant to create them.
std::vector<std::string> files_of(pid_t pid) {
  for (int i = 0; i < 150; ++i) {
    const auto locks = dds::shm_lock_files_held_by(pid);
    if (!locks.empty()) {
      std::this_thread::sleep_for(300ms);  // its ports open after its segment
      std::vector<std::string> files;
      for (const auto& lock : dds::shm_lock_files_held_by(pid)) {
        for (const auto& f : dds::shm_files_of_lock(lock)) {
          if (std::filesystem::exists(f)) {
            files.push_back(f);
          }
        }
      }
      return files;
    }
    std::this_thread::sleep_for(100ms);
  }
  return {};
}

std::vector<std::string> still_there(const std::vector<std::string>& files) {
  std::vector<std::string> left;
  for (const auto& f : files) {
    if (std::filesystem::exists(f)) {
      left.push_back(f);
    }
  }
  return left;
}

std::string joined(const std::vector<std::string>& files) {
  std::string s;
  for (const auto& f : files) {
    s += f + " ";
  }
  return s;
}

TEST(ShmClean, RemovesTheFilesOfAKilledParticipantAndKeepsThoseOfALiveOne) {
  const std::string dir = scratch_dir("shm_clean");
  auto killed = ChildProcess::start(peer_argv(test_domain_id(1)), dir + "/killed.log");
  auto alive = ChildProcess::start(peer_argv(test_domain_id(2)), dir + "/alive.log");
  const auto killed_files = files_of(killed.pid());
  const auto alive_files = files_of(alive.pid());
  ASSERT_FALSE(killed_files.empty()) << "no SHM lock held by the peer: " << read_file(dir + "/killed.log");
  ASSERT_FALSE(alive_files.empty()) << read_file(dir + "/alive.log");

  killed.signal(SIGKILL);
  ASSERT_TRUE(killed.wait_for(5s).has_value());
  // Fast DDS leaves them behind: what the cleaner is for.
  EXPECT_EQ(still_there(killed_files).size(), killed_files.size());
  std::this_thread::sleep_for(1100ms);  // older than the cleaner's 1 s guard
  const auto removed = dds::remove_dead_shm_segments(dds::kShmDir, 1s);

  ASSERT_TRUE(removed.has_value()) << removed.error().message;
  EXPECT_GE(removed->segments_removed, 1);
  EXPECT_TRUE(still_there(killed_files).empty()) << joined(still_there(killed_files));
  EXPECT_EQ(still_there(alive_files), alive_files) << "a live participant's file was removed";
  EXPECT_TRUE(alive.running());
  alive.stop();
}

TEST(ShmClean, ALaunchWhoseChildWasKilledLeavesNoneOfItsFilesBehind) {
  const std::string dir = scratch_dir("shm_clean_launch");
  const std::string yaml = dir + "/launch.yaml";
  {
    std::string args;
    for (const auto& a : peer_argv(test_domain_id(3))) {
      args += (args.empty() ? "" : ", ") + std::string("'") + a + "'";
    }
    std::FILE* f = std::fopen(yaml.c_str(), "w");
    ASSERT_NE(f, nullptr);
    // The first argv element is the exec; the launcher finds dds_peer in its bin folder. Its
    // death ends the run (ends_run), so the launcher exits and cleans up.
    std::fprintf(f,
                 "processes:\n  - name: peer\n    exec: dds_peer\n    ends_run: true\n"
                 "    args: [%s]\n",
                 args.substr(args.find(',') + 2).c_str());
    std::fclose(f);
  }
  auto launcher = ChildProcess::start({std::string(MRAC_BIN_DIR) + "/mrac-launch", yaml, "--out",
                                       dir + "/out", "--timeout-s", "60"},
                                      dir + "/launcher.log");
  pid_t peer = -1;
  for (int i = 0; i < 100 && peer < 0; ++i) {
    std::this_thread::sleep_for(100ms);
    std::error_code error;
    for (const auto& task : std::filesystem::directory_iterator("/proc", error)) {
      const std::string stat = read_file(task.path().string() + "/stat");
      const auto close = stat.rfind(')');
      if (close != std::string::npos && stat.find("(dds_peer)") != std::string::npos &&
          std::stoi(stat.substr(close + 4)) == launcher.pid()) {
        peer = std::stoi(task.path().filename().string());
      }
    }
  }
  ASSERT_GT(peer, 0) << read_file(dir + "/launcher.log");
  const auto files = files_of(peer);
  ASSERT_FALSE(files.empty()) << read_file(dir + "/out/logs/peer.log");
  std::this_thread::sleep_for(1100ms);  // older than the launcher's 1 s guard

  ASSERT_EQ(::kill(peer, SIGKILL), 0);
  const auto code = launcher.wait_for(30s);

  ASSERT_TRUE(code.has_value()) << read_file(dir + "/out/logs/launch.log");
  EXPECT_TRUE(still_there(files).empty())
      << joined(still_there(files)) << "\n" << read_file(dir + "/out/logs/launch.log");
}

}  // namespace
}  // namespace mrac::test
