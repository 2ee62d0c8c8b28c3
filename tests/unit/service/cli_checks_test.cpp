#include "mrac/service/cli_checks.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mrac::service {
namespace {

// Parses `--value <text>` into a double checked by `validator`; "" or the error message.
std::string parse_with(const CLI::Validator& validator, const std::string& text) {
  CLI::App app{"test"};
  double value = 0.0;
  app.add_option("--value", value)->check(validator);
  std::vector<std::string> args = {"--value=" + text};
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(FiniteRange, RefusesNanAndInfinityNamingTheOption) {
  // CLI::Range(0.01, 90.0) accepted "nan": both of its comparisons are false.
  for (const std::string text : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400"}) {
    EXPECT_EQ(parse_with(finite_range(0.01, 90.0), text),
              "--value: '" + text + "' is not a finite number");
  }
}

TEST(FiniteRange, RefusesOutOfRangeAndNonNumbers) {
  EXPECT_EQ(parse_with(finite_range(0.0, 100.0), "150"), "--value: 150 is out of range [0, 100]");
  EXPECT_EQ(parse_with(finite_range(0.1, 0.95), "0.05"),
            "--value: 0.05 is out of range [0.1, 0.95]");
  EXPECT_EQ(parse_with(finite_range(0.0, 1.0), "fast"), "--value: 'fast' is not a number");
  EXPECT_EQ(parse_with(finite_range(0.0, 1.0), "1x"), "--value: '1x' is not a number");
}

TEST(FiniteRange, AcceptsTheBounds) {
  EXPECT_EQ(parse_with(finite_range(0.01, 90.0), "0.01"), "");
  EXPECT_EQ(parse_with(finite_range(0.01, 90.0), "90"), "");
  EXPECT_EQ(parse_with(finite_range(0.0, 1e6), "2.5e3"), "");
}

TEST(Finite, RefusesOnlyNonFiniteValues) {
  EXPECT_EQ(parse_with(finite(), "-1e300"), "");
  EXPECT_EQ(parse_with(finite(), "nan"), "--value: 'nan' is not a finite number");
  EXPECT_EQ(parse_with(finite(), "-inf"), "--value: '-inf' is not a finite number");
}

}  // namespace
}  // namespace mrac::service
