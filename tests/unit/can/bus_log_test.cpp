#include "mrac/can/bus_log.hpp"

#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "scripted_bus.hpp"

namespace mrac::can {
namespace {

using testing::make_frame;
using testing::same_frame;

constexpr std::int64_t kWall_ns = 1'700'000'000'123'456'789;  // (1700000000.123456)

std::string line_of(const CanFrame& frame, std::int64_t wall_ns = kWall_ns,
                    std::string_view iface = "can0") {
  std::array<char, kMaxLogLineBytes> out{};
  const std::size_t size = format_log_line(frame, wall_ns, iface, out);
  return std::string(out.data(), size);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

// Simulated clocks for the writer.
std::int64_t g_wall_ns = kWall_ns;
std::int64_t sim_wall_ns() noexcept { return g_wall_ns; }
const LogClock kSimClock{.wall_ns = &sim_wall_ns, .monotonic_ns = &testing::sim_clock_ns};

TEST(BusLogFormat, WritesCandumpLines) {
  CanFrame extended = make_frame(0x18FF50E5, 8, 1);
  extended.extended = true;
  CanFrame rtr = make_frame(0x701, 0);
  rtr.rtr = true;
  CanFrame rtr_with_dlc = make_frame(0x123, 3);
  rtr_with_dlc.rtr = true;
  CanFrame error_frame = make_frame(0x004, 8);
  error_frame.data = {0, 0x04, 0, 0, 0, 0, 0, 0};
  error_frame.error = true;
  CanFrame data = make_frame(0x123, 4);
  data.data = {0xDE, 0xAD, 0xBE, 0xEF};

  EXPECT_EQ(line_of(data), "(1700000000.123456) can0 123#DEADBEEF\n");
  EXPECT_EQ(line_of(make_frame(0x080, 0)), "(1700000000.123456) can0 080#\n");
  EXPECT_EQ(line_of(extended, 1'000, "vcan0"), "(0.000001) vcan0 18FF50E5#0102030405060708\n");
  EXPECT_EQ(line_of(rtr), "(1700000000.123456) can0 701#R\n");
  EXPECT_EQ(line_of(rtr_with_dlc), "(1700000000.123456) can0 123#R3\n");
  EXPECT_EQ(line_of(error_frame), "(1700000000.123456) can0 20000004#0004000000000000\n");
}

TEST(BusLogFormat, RefusesWhatItCannotWrite) {
  std::array<char, kMaxLogLineBytes> out{};
  std::array<char, 20> short_out{};

  EXPECT_EQ(format_log_line(make_frame(0x800, 0), 0, "can0", out), 0U);
  EXPECT_EQ(format_log_line(make_frame(0x100, 9), 0, "can0", out), 0U);
  EXPECT_EQ(format_log_line(make_frame(0x100, 1), -1, "can0", out), 0U);
  EXPECT_EQ(format_log_line(make_frame(0x100, 1), 0, "", out), 0U);
  EXPECT_EQ(format_log_line(make_frame(0x100, 1), 0, "a name with spaces", out), 0U);
  EXPECT_EQ(format_log_line(make_frame(0x100, 8), kWall_ns, "can0", short_out), 0U);
}

TEST(BusLogFormat, LongestLineFits) {
  CanFrame frame = make_frame(0x1FFFFFFF, 8);
  frame.extended = true;
  std::array<char, kMaxLogLineBytes> out{};

  const std::size_t size =
      format_log_line(frame, std::numeric_limits<std::int64_t>::max(), "abcdefghijklmno", out);

  EXPECT_GT(size, 0U);
  EXPECT_LE(size, kMaxLogLineBytes);
}

TEST(BusLogParse, ReadsCandumpLines) {
  auto standard = parse_log_line("(1436509052.249713) vcan0 44C#A1A2A3A4\n");
  auto extended = parse_log_line("(1436509052.249713) can1 18ff50e5#0102");
  auto rtr = parse_log_line("(0.5) can0 123#R7\r\n");
  auto error_frame = parse_log_line("(1.000000) can0 20000080#0000000000000000");

  ASSERT_TRUE(standard.has_value()) << standard.error().message;
  EXPECT_EQ(standard->wall_time_ns, 1'436'509'052'249'713'000);
  EXPECT_EQ(standard->iface, "vcan0");
  EXPECT_EQ(standard->frame.id, 0x44CU);
  EXPECT_EQ(standard->frame.dlc, 4);
  EXPECT_EQ(standard->frame.data, (std::array<std::uint8_t, 8>{0xA1, 0xA2, 0xA3, 0xA4}));
  ASSERT_TRUE(extended.has_value()) << extended.error().message;
  EXPECT_TRUE(extended->frame.extended);
  EXPECT_EQ(extended->frame.id, 0x18FF50E5U);
  ASSERT_TRUE(rtr.has_value()) << rtr.error().message;
  EXPECT_EQ(rtr->wall_time_ns, 500'000'000);
  EXPECT_TRUE(rtr->frame.rtr);
  EXPECT_EQ(rtr->frame.dlc, 7);
  ASSERT_TRUE(error_frame.has_value()) << error_frame.error().message;
  EXPECT_TRUE(error_frame->frame.error);
  EXPECT_FALSE(error_frame->frame.extended);
  EXPECT_EQ(error_frame->frame.id, 0x80U);
}

TEST(BusLogParse, BadLinesSayWhatIsWrong) {
  struct Case {
    const char* line;
    const char* says;
  };
  const Case cases[] = {
      {"", "does not start with"},
      {"1436509052.249713 vcan0 44C#A1", "does not start with"},
      {"(1436509052) vcan0 44C#A1", "time stamp"},
      {"(x.1) vcan0 44C#A1", "time stamp"},
      {"(1.1234567890) vcan0 44C#A1", "time stamp"},
      {"(1.1) 44C#A1", "interface name"},
      {"(1.1) vcan0 44CA1", "no '#'"},
      {"(1.1) vcan0 44#A1", "3 (standard) or 8 (extended)"},
      {"(1.1) vcan0 G4C#A1", "3 (standard) or 8 (extended)"},
      {"(1.1) vcan0 800#A1", "standard id above 7FF"},
      {"(1.1) vcan0 40000000#A1", "extended id above 1FFFFFFF"},
      {"(1.1) vcan0 44C#A", "0-8 bytes"},
      {"(1.1) vcan0 44C#A1A2A3A4A5A6A7A8A9", "0-8 bytes"},
      {"(1.1) vcan0 44C#ZZ", "0-8 bytes"},
      {"(1.1) vcan0 44C##1A1", "CAN FD"},
      {"(1.1) vcan0 44C#R9", "RTR"},
      {"(1.1) vcan0 44C#R12", "RTR"},
      {"(1.1) vcan0 44C#A1 extra", "unexpected text"},
  };
  for (const Case& c : cases) {
    auto record = parse_log_line(c.line);

    ASSERT_FALSE(record.has_value()) << c.line;
    EXPECT_NE(record.error().message.find(c.says), std::string::npos)
        << c.line << " -> " << record.error().message;
  }
}

TEST(BusLogParse, SeededRandomFramesRoundTrip) {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 5000; ++n) {
    CanFrame frame;
    frame.error = rng() % 16 == 0;
    frame.extended = !frame.error && rng() % 2 == 0;
    frame.rtr = !frame.error && rng() % 8 == 0;
    frame.id = static_cast<std::uint32_t>(rng() % (frame.error      ? 0x400
                                                   : frame.extended ? kMaxExtendedId + 1ULL
                                                                    : kMaxStandardId + 1ULL));
    frame.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (std::size_t i = 0; i < frame.dlc && !frame.rtr; ++i) {
      frame.data[i] = static_cast<std::uint8_t>(rng());
    }
    const auto wall_ns = static_cast<std::int64_t>(rng() % 4'000'000'000'000'000'000ULL);

    auto record = parse_log_line(line_of(frame, wall_ns, "can0"));

    ASSERT_TRUE(record.has_value()) << record.error().message;
    EXPECT_TRUE(same_frame(record->frame, frame)) << line_of(frame, wall_ns);
    EXPECT_EQ(record->wall_time_ns, wall_ns / 1000 * 1000);
    EXPECT_EQ(record->iface, "can0");
  }
}

class BusLogWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::g_sim_now_ns = 0;
    g_wall_ns = kWall_ns;
    path_ = ::testing::TempDir() + "bus_log_test_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
  }
  std::string path_;
};

TEST_F(BusLogWriterTest, BuffersAndFlushesAtLeastOncePerSecond) {
  auto writer = BusLogWriter::open(path_, "can0", kSimClock);
  ASSERT_TRUE(writer.has_value()) << writer.error().message;

  writer->log(make_frame(0x181, 1));
  writer->log(make_frame(0x182, 1));
  const std::string after_two = read_file(path_);
  testing::g_sim_now_ns = 999'000'000;
  writer->flush_if_due();
  const std::string before_a_second = read_file(path_);
  testing::g_sim_now_ns = 1'000'000'000;
  writer->flush_if_due();
  const std::string after_a_second = read_file(path_);
  writer->log(make_frame(0x183, 1));
  testing::g_sim_now_ns = 2'100'000'000;
  writer->log(make_frame(0x184, 1));  // logging past the interval flushes too
  const std::string after_four = read_file(path_);

  EXPECT_EQ(after_two, "");
  EXPECT_EQ(before_a_second, "");
  EXPECT_EQ(lines_of(after_a_second).size(), 2U);
  EXPECT_EQ(lines_of(after_four).size(), 4U);
  EXPECT_EQ(writer->lines_logged(), 4U);
}

TEST_F(BusLogWriterTest, CloseFlushesAndTheFileParsesBack) {
  std::vector<CanFrame> frames;
  {
    auto writer = BusLogWriter::open(path_, "caneth0", kSimClock);
    ASSERT_TRUE(writer.has_value()) << writer.error().message;
    for (std::uint32_t i = 0; i < 3000; ++i) {  // more than one buffer's worth
      frames.push_back(make_frame(0x100 + i % 0x600, static_cast<std::uint8_t>(i % 9),
                                  static_cast<std::uint8_t>(i)));
      g_wall_ns += 1'000'000;
      writer->log(frames.back());
    }
  }  // the destructor closes

  const std::vector<std::string> lines = lines_of(read_file(path_));

  ASSERT_EQ(lines.size(), frames.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto record = parse_log_line(lines[i]);
    ASSERT_TRUE(record.has_value()) << record.error().message;
    EXPECT_TRUE(same_frame(record->frame, frames[i])) << lines[i];
    EXPECT_EQ(record->iface, "caneth0");
    EXPECT_EQ(record->wall_time_ns,
              kWall_ns / 1000 * 1000 + static_cast<std::int64_t>(i + 1) * 1'000'000);
  }
}

TEST_F(BusLogWriterTest, InvalidFramesAreCountedAsLost) {
  auto writer = BusLogWriter::open(path_, "can0", kSimClock);
  ASSERT_TRUE(writer.has_value()) << writer.error().message;

  writer->log(make_frame(0x800, 1));
  writer->close();

  EXPECT_EQ(writer->lines_logged(), 0U);
  EXPECT_EQ(writer->lines_lost(), 1U);
  EXPECT_EQ(read_file(path_), "");
}

TEST_F(BusLogWriterTest, OpenErrorsNameThePath) {
  auto no_dir = BusLogWriter::open("/nonexistent-dir/x.log", "can0");
  auto bad_iface = BusLogWriter::open(path_, "can 0");

  ASSERT_FALSE(no_dir.has_value());
  EXPECT_NE(no_dir.error().message.find("/nonexistent-dir/x.log"), std::string::npos);
  ASSERT_FALSE(bad_iface.has_value());
  EXPECT_NE(bad_iface.error().message.find("'can 0'"), std::string::npos);
}

TEST_F(BusLogWriterTest, LoggingBusLogsBothDirectionsWithReceiveTimes) {
  auto inner = std::make_unique<testing::ScriptedBus>();
  testing::ScriptedBus& script = *inner;
  auto writer = BusLogWriter::open(path_, "can0", kSimClock);
  ASSERT_TRUE(writer.has_value()) << writer.error().message;
  BusLoggingBus bus(std::move(inner), std::move(*writer));
  testing::g_sim_now_ns = 5'000'000'000;
  // Received 2 ms ago on the monotonic clock: logged 2 ms before the wall clock's now.
  script.incoming.push_back(ReceivedFrame{make_frame(0x181, 2, 0x11), 4'998'000'000});
  ReceivedFrame got;

  ASSERT_EQ(bus.send(make_frame(0x201, 1, 0x22)), BusStatus::kOk);
  ASSERT_EQ(bus.receive(got, std::chrono::nanoseconds(0)), BusStatus::kOk);
  ASSERT_EQ(bus.receive(got, std::chrono::nanoseconds(0)), BusStatus::kTimeout);
  script.send_result = BusStatus::kError;
  ASSERT_EQ(bus.send(make_frame(0x202, 1)), BusStatus::kError);
  bus.writer().close();

  EXPECT_EQ(read_file(path_),
            "(1700000000.123456) can0 201#22\n"
            "(1700000000.121456) can0 181#1112\n");
}

TEST_F(BusLogWriterTest, LoggingBusCanLogOneDirectionOnly) {
  auto inner = std::make_unique<testing::ScriptedBus>();
  inner->incoming.push_back(ReceivedFrame{make_frame(0x181, 0), 0});
  auto writer = BusLogWriter::open(path_, "can0", kSimClock);
  ASSERT_TRUE(writer.has_value()) << writer.error().message;
  BusLoggingBus bus(std::move(inner), std::move(*writer), LogDirection::kReceived);
  ReceivedFrame got;
  const std::array batch = {make_frame(0x201, 0), make_frame(0x202, 0)};

  ASSERT_EQ(bus.send_batch(batch), BusStatus::kOk);
  ASSERT_EQ(bus.receive(got, std::chrono::nanoseconds(0)), BusStatus::kOk);
  bus.writer().close();

  EXPECT_EQ(lines_of(read_file(path_)).size(), 1U);
  EXPECT_NE(read_file(path_).find("181#"), std::string::npos);
}

}  // namespace
}  // namespace mrac::can
