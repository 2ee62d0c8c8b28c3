// The number-to-text and JSON helpers every report and summary is written with
// (libs/common text.hpp): the exact text, since tests and tools parse what they write.
#include "mrac/common/text.hpp"

#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <limits>
#include <string>
#include <vector>

namespace mrac {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(NumberText, ShortestTextReadsBackAsTheSameDouble) {
  for (const double value : {0.1, 1.0 / 3.0, 20.0, -0.5208251714902741, 1e-300, 6.02e23}) {
    const std::string text = number_text(value);
    double back = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(back, value) << text;
  }
  EXPECT_EQ(number_text(20.0), "20");
  EXPECT_EQ(number_text(0.1), "0.1");
}

TEST(NumberText, SignificantDigitsArePrintfG) {
  EXPECT_EQ(number_text(3.14159265, 6), "3.14159");
  EXPECT_EQ(number_text(0.25, 6), "0.25");
  EXPECT_EQ(number_text(1234567.0, 6), "1.23457e+06");
  EXPECT_EQ(number_text(0.5, 4), "0.5");
}

TEST(FixedText, DecimalsArePrintfF) {
  EXPECT_EQ(fixed_text(12.0, 3), "12.000");
  EXPECT_EQ(fixed_text(0.0015, 3), "0.002");
  EXPECT_EQ(fixed_text(-2.5, 1), "-2.5");
  EXPECT_EQ(fixed_text(7.6, 0), "8");
}

TEST(JsonNumber, NonFiniteIsNull) {
  EXPECT_EQ(json_number(kNaN), "null");
  EXPECT_EQ(json_number(kInf, 6), "null");
  EXPECT_EQ(json_number(-kInf), "null");
  EXPECT_EQ(json_number(1.5), "1.5");
  EXPECT_EQ(json_number(1.0 / 3.0, 4), "0.3333");
}

TEST(JsonArray, CommaSpaceSeparatedNumbers) {
  EXPECT_EQ(json_array(std::array<double, 4>{0.1, 2.0, kNaN, -3.0}), "[0.1, 2, null, -3]");
  EXPECT_EQ(json_array(std::array<double, 2>{3.14159265, 1e-7}, 6), "[3.14159, 1e-07]");
  EXPECT_EQ(json_array(std::vector<double>{}), "[]");
}

TEST(JsonList, EachItemByItsElementFunction) {
  const std::vector<int> pids{12, 345};
  EXPECT_EQ(json_list(pids, [](int pid) { return std::to_string(pid); }), "[12, 345]");
  const std::vector<std::string> args{"--law", "mrac \"dr\""};
  EXPECT_EQ(json_list(args, [](const std::string& s) { return json_string(s); }),
            R"(["--law", "mrac \"dr\""])");
  EXPECT_EQ(json_list(std::vector<int>{}, [](int) { return std::string("x"); }), "[]");
}

TEST(JsonString, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_string("plain"), R"("plain")");
  EXPECT_EQ(json_string("a\"b\\c"), R"("a\"b\\c")");
  EXPECT_EQ(json_string("line\nnext\ttab\r"), R"("line\nnext\ttab\r")");
  EXPECT_EQ(json_string(std::string("\x01", 1)), R"("\u0001")");
  EXPECT_EQ(json_string(""), R"("")");
}

}  // namespace
}  // namespace mrac
