// Test peer for discovery times: one participant with a JointState writer and reader; exits 0
// once both matched `--peers` endpoints (every probe's, its own included) and prints the time
// from `--start-ns` (CLOCK_REALTIME, the same for every probe of a run) to then.
//   discovery_probe --peers 12 --start-ns 1765958400000000000 --timeout-s 30 --dds-profile X
#include <chrono>
#include <cstdio>
#include <thread>

#include "mrac/common/clock.hpp"
#include "mrac/dds/publisher.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/service/dds_setup.hpp"

int main(int argc, char** argv) {
  CLI::App app{"discovery probe"};
  mrac::service::CommonOptions common;
  mrac::service::add_common_options(app, common);
  int peers = 2;
  std::int64_t start_ns = 0;
  double timeout_s = 30.0;
  std::string name = "probe";
  app.add_option("--peers", peers)->check(CLI::Range(1, 1000));
  app.add_option("--start-ns", start_ns)->required();
  app.add_option("--timeout-s", timeout_s)->check(CLI::Range(1.0, 600.0));
  app.add_option("--name", name);
  if (const int code = mrac::service::parse_cli(app, argc, argv); code >= 0) {
    return code;
  }
  auto participant = mrac::service::make_participant(common, name);
  if (!participant) {
    std::fprintf(stderr, "discovery_probe: %s\n", participant.error().message.c_str());
    return 1;
  }
  mrac::dds::TopicQos qos;
  qos.preset = mrac::dds::QosPreset::kStatus;
  auto pub = mrac::dds::Publisher<mrac::msg::JointState>::create(**participant, qos);
  auto sub = mrac::dds::Subscriber<mrac::msg::JointState>::create(
      **participant, qos, mrac::dds::SubscriberCallbacks<mrac::msg::JointState>{});
  if (!pub || !sub) {
    std::fprintf(stderr, "discovery_probe: cannot create the endpoints\n");
    return 1;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while ((*pub)->matched() < peers || (*sub)->stats().matched < peers) {
    if (std::chrono::steady_clock::now() > end) {
      std::printf("timeout: writer matched %d, reader matched %d of %d\n", (*pub)->matched(),
                  (*sub)->stats().matched, peers);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::printf("matched_ms %.1f\n", static_cast<double>(mrac::realtime_ns() - start_ns) / 1e6);
  std::fflush(stdout);
  // Stay until the others matched too (they would lose us otherwise): the test stops us.
  std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
  return 0;
}
