#include "capture.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <thread>

namespace mrac::test {

using namespace std::chrono_literals;

namespace {

void send_udp_probe(std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    return;
  }
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const char probe[] = "probe";
  sendto(fd, probe, sizeof(probe), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  close(fd);
}

}  // namespace

bool tshark_installed() { return std::system("command -v tshark > /dev/null 2>&1") == 0; }

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

std::optional<LoopbackCapture> LoopbackCapture::start(const std::string& dir,
                                                      const std::string& filter,
                                                      std::uint16_t probe_port,
                                                      std::string& error) {
  const std::string log = dir + "/tshark.log";
  LoopbackCapture capture(ChildProcess::start({"/usr/bin/env", "tshark", "-i", "lo", "-f", filter,
                                               "-l", "-P", "-w", dir + "/capture.pcapng"},
                                              log),
                          dir);
  const auto ready_by = std::chrono::steady_clock::now() + 30s;
  while (read_file(log).find("Len=") == std::string::npos) {
    if (!capture.process_.running() || std::chrono::steady_clock::now() > ready_by) {
      error = "tshark did not start capturing within 30 s: " + read_file(log);
      return std::nullopt;
    }
    send_udp_probe(probe_port);
    std::this_thread::sleep_for(20ms);
  }
  return capture;
}

std::string LoopbackCapture::stop() {
  std::this_thread::sleep_for(300ms);  // let dumpcap write the last packets
  process_.signal(SIGINT);
  if (!process_.wait_for(10s)) {
    process_.stop();
  }
  return dir_ + "/capture.pcapng";
}

RunResult LoopbackCapture::read(const std::vector<std::string>& extra_args,
                                const std::string& log_name) const {
  std::vector<std::string> argv{"/usr/bin/env", "tshark", "-r", dir_ + "/capture.pcapng"};
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  return run(argv, 60s, dir_ + "/" + log_name);
}

}  // namespace mrac::test
