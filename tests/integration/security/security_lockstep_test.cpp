// The lock-step paper run (docs/paper.md) secured gives the RMS tracking errors of the same run
// without security: DDS Security changes how samples travel, not what the control loop
// computes (docs/security.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "security_pki.hpp"
#include "system_run.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

// The array after `"rms_deg": [` in mrac-report's JSON.
std::vector<double> rms_of(const std::string& json) {
  std::vector<double> out;
  auto pos = json.find("\"rms_deg\": [");
  if (pos == std::string::npos) {
    return out;
  }
  const char* p = json.c_str() + pos + std::string("\"rms_deg\": [").size();
  while (*p != ']' && *p != '\0') {
    char* end = nullptr;
    out.push_back(std::strtod(p, &end));
    if (end == p) {
      break;
    }
    p = end;
    while (*p == ',' || *p == ' ') {
      ++p;
    }
  }
  return out;
}

std::vector<double> lockstep_rms(const std::string& name, unsigned salt,
                                 std::vector<std::string> extra) {
  std::vector<std::string> args = {"--lockstep", "--law", "mrac",      "--trajectory", "sine:T=20",
                                   "--duration", "40",    "--timeout", "300"};
  args.insert(args.end(), extra.begin(), extra.end());
  SystemRun system({name, args, salt});
  const auto code = system.launcher().wait_for(360s);
  EXPECT_TRUE(code.has_value()) << system.launch_log();
  EXPECT_EQ(code.value_or(-1), 0) << system.launch_log();
  const auto report = run({std::string(MRAC_BIN_DIR) + "/mrac-report", system.out(), "--law",
                           "mrac", "--duration", "40", "--json", system.out() + "/report.json"},
                          60s, system.out() + "/report.log");
  EXPECT_EQ(report.exit_code, 0) << report.output;
  return rms_of(read_file(system.out() + "/report.json"));
}

TEST(SecurityLockstep, PaperRunSecuredHasTheRmsOfTheUnsecuredRun) {
  const std::string pki = security_pki();
  const auto plain = lockstep_rms("security_lockstep_plain", 71, {});
  const auto secured =
      lockstep_rms("security_lockstep_secured", 72, {"--secure", pki, "--protection", "ENCRYPT"});
  ASSERT_EQ(plain.size(), 4u);
  ASSERT_EQ(secured.size(), 4u);
  for (std::size_t j = 0; j < 4; ++j) {
    std::printf("joint %zu: secured (ENCRYPT) %.6f deg, unsecured %.6f deg\n", j + 1, secured[j],
                plain[j]);
    EXPECT_NEAR(secured[j], plain[j], 0.01 * plain[j]) << "joint " << j + 1;
  }
}

}  // namespace
}  // namespace mrac::test
