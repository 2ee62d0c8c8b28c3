// mrac-ipc-baseline: the raw IPC round trip of this machine, the floor the control loop is
// compared with (docs/performance.md). Two processes ping-pong one JointState-sized payload per period.
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mrac/service/cli_checks.hpp"
#include "mrac/service/run_main.hpp"
#include "ping_pong.hpp"

namespace {

std::string summary_json(const mrac::ipc::PingPongResult& r) {
  std::vector<std::int64_t> v = r.rtt_ns;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    if (v.empty()) {
      return 0.0;
    }
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
    return static_cast<double>(v[std::min(i, v.size() - 1)]) / 1000.0;
  };
  std::ostringstream out;
  out << "{\"count\": " << v.size() << ", \"lost\": " << r.lost << ", \"p50\": " << at(0.50)
      << ", \"p90\": " << at(0.90) << ", \"p99\": " << at(0.99) << ", \"p999\": " << at(0.999)
      << ", \"max\": " << (v.empty() ? 0.0 : static_cast<double>(v.back()) / 1000.0) << "}";
  return out.str();
}

// Runs one baseline in a fresh child process (Fast DDS must not be used across a fork) and
// returns its summary JSON.
template <class Run>
mrac::Result<std::string> in_child(Run run) {
  std::array<int, 2> pipe_fds{};
  if (pipe(pipe_fds.data()) != 0) {
    return mrac::fail("pipe failed");
  }
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    return mrac::fail("fork failed");
  }
  if (child == 0) {
    close(pipe_fds[0]);
    const auto r = run();
    const std::string text = r ? summary_json(*r) : "!" + r.error().message;
    const ssize_t written = write(pipe_fds[1], text.data(), text.size());
    _exit(written == static_cast<ssize_t>(text.size()) ? 0 : 1);
  }
  close(pipe_fds[1]);
  std::string text;
  std::array<char, 4096> buffer{};
  ssize_t n = 0;
  while ((n = read(pipe_fds[0], buffer.data(), buffer.size())) > 0) {
    text.append(buffer.data(), static_cast<std::size_t>(n));
  }
  close(pipe_fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  if (text.empty() || text[0] == '!') {
    return mrac::fail(text.empty() ? "the baseline process failed" : text.substr(1));
  }
  return text;
}

mrac::service::Outcome run(mrac::service::Main& main) {
  using namespace mrac;
  CLI::App& app = main.app;
  const service::CommonOptions& common = main.common;
  ipc::PingPongConfig config;
  std::string transport = "all";
  std::string json_file;
  app.add_option("--transport", transport, "uds, dds (loop QoS), dds-plain (no deadline) or all")
      ->check(CLI::IsMember({"uds", "dds", "dds-plain", "all"}));
  app.add_option("--rate", config.rate_hz, "Round trips per second")
      ->check(service::control_rate());
  app.add_option("--count", config.count, "Timed round trips (after 200 warm-up ones)")
      ->check(CLI::Range(10, 10'000'000));
  app.add_option("--ping-cpu", config.ping_cpu, "Pin the ping process (-1: no)")
      ->check(CLI::Range(-1, 1023));
  app.add_option("--pong-cpu", config.pong_cpu, "Pin the echo process (-1: no)")
      ->check(CLI::Range(-1, 1023));
  app.add_option("--json", json_file, "Write the results here");
  app.add_flag("--unkeyed-probe", config.unkeyed_probe,
               "DDS: ping-pong GatewayStatus (unkeyed, plain) instead of JointState");
  app.add_flag("--waitset", config.waitset,
               "DDS: the ping side waits on a WaitSet instead of a listener");
  if (const auto code = main.start()) {
    return *code;
  }
  std::ostringstream json;
  json << "{\"rate_hz\": " << config.rate_hz << ", \"payload_bytes\": " << ipc::kPayloadBytes
       << ", \"dds_type\": \"" << (config.unkeyed_probe ? "GatewayStatus" : "JointState")
       << "\", \"ping_reader\": \"" << (config.waitset ? "waitset" : "listener")
       << "\", \"ping_cpu\": " << config.ping_cpu << ", \"pong_cpu\": " << config.pong_cpu;
  const auto record = [&](const char* name, const Result<std::string>& r) {
    if (!r) {
      spdlog::error("{}: {}", name, r.error().message);
      return false;
    }
    const std::string& s = *r;
    json << ", \"" << name << "\": " << s;
    std::cout << name << " " << s << "\n";
    return true;
  };
  bool ok = true;
  if (transport == "uds" || transport == "all") {
    ok &= record("uds_rtt_us", in_child([&] { return ipc::run_uds(config); }));
  }
  if (transport == "dds" || transport == "all") {
    ok &= record("dds_rtt_us", in_child([&] { return ipc::run_dds(config, common, true); }));
  }
  if (transport == "dds-plain" || transport == "all") {
    ok &= record("dds_plain_rtt_us", in_child([&] { return ipc::run_dds(config, common, false); }));
  }
  json << "}\n";
  if (!json_file.empty()) {
    std::ofstream(json_file) << json.str();
  }
  return ok ? service::kExitOk : service::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-ipc-baseline",
       .about = "mrac-ipc-baseline: two-process ping-pong RTT over Unix datagram sockets and "
                "Fast DDS (the project's profile), one JointState-sized payload per period"},
      argc, argv, run);
}
