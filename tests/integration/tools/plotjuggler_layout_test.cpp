// deploy/plotjuggler/mrac_recording.xml cannot rot: every data file it loads is one that
// tools/plotjuggler_csv.py writes from a real mrac-record recording, and every curve it draws is
// a column of that file (docs/operations.md, "PlotJuggler").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "process.hpp"

namespace mrac::test {
namespace {

using namespace std::chrono_literals;

const std::string kLayout = std::string(MRAC_SOURCE_DIR) + "/deploy/plotjuggler/mrac_recording.xml";
const std::string kSplit = std::string(MRAC_SOURCE_DIR) + "/tools/plotjuggler_csv.py";

std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

std::set<std::string> header_of(const std::string& path) {
  std::set<std::string> columns;
  const auto lines = lines_of(path);
  if (!lines.empty()) {
    std::istringstream cells(lines[0]);
    for (std::string cell; std::getline(cells, cell, ',');) {
      columns.insert(cell);
    }
  }
  return columns;
}

TEST(PlotJugglerLayout, EveryCurveIsAColumnOfARecordingFileAndEveryFileExists) {
  const std::string dir = scratch_dir("tools_plotjuggler_layout");
  std::filesystem::remove_all(dir + "/rec");
  std::filesystem::remove_all(dir + "/pj");
  const std::string domain = std::to_string(test_domain_id(23));
  auto recorder = ChildProcess::start({bin_path("mrac-record"), "--out", dir + "/rec", "--domain",
                                       domain, "--flush-interval-s", "0.2"},
                                      dir + "/record.log");
  // Joint 1's samples of every topic: the split puts them in the _joint1 files only.
  const RunResult pub = run({bin_path("tools_topic_pub"), "--topics", "all", "--count", "50",
                             "--rate-hz", "100", "--domain", domain},
                            60s, dir + "/pub.log");
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(recorder.stop(), 0) << read_file(dir + "/record.log");
  ASSERT_EQ(pub.exit_code, 0) << pub.output;

  const RunResult split = run({"/usr/bin/python3", kSplit, dir + "/rec", "--out", dir + "/pj"}, 60s,
                              dir + "/split.log");
  ASSERT_EQ(split.exit_code, 0) << split.output;
  EXPECT_GT(lines_of(dir + "/pj/JointState_joint1.csv").size(), 1U) << "no joint 1 rows";
  EXPECT_EQ(lines_of(dir + "/pj/JointState_joint2.csv").size(), 1U) << "joint 2: header only";

  const std::string layout = read_file(kLayout);
  ASSERT_FALSE(layout.empty()) << kLayout;
  std::map<std::string, std::set<std::string>> columns;  // prefix -> the file's header
  const std::regex file_entry(R"re(<fileInfo filename="([^"]+)" prefix="([^"]+)">)re");
  for (std::sregex_iterator it(layout.begin(), layout.end(), file_entry), end; it != end; ++it) {
    const std::string path = dir + "/pj/" + (*it)[1].str();
    ASSERT_TRUE(std::filesystem::exists(path)) << kLayout << " loads " << (*it)[1];
    columns[(*it)[2]] = header_of(path);
    EXPECT_TRUE(columns[(*it)[2]].contains("time_s")) << path;
  }
  EXPECT_EQ(columns.size(), 18U) << "4 keyed topics x 4 joints, SafetyState, GatewayStatus";
  std::size_t curves = 0;
  const std::regex curve(R"re(<curve name="([^"/]+)/([^"]+)")re");
  for (std::sregex_iterator it(layout.begin(), layout.end(), curve), end; it != end; ++it) {
    ++curves;
    const std::string prefix = (*it)[1];
    ASSERT_TRUE(columns.contains(prefix)) << "curve " << (*it)[0] << ": no file with that prefix";
    EXPECT_TRUE(columns.at(prefix).contains((*it)[2]))
        << "curve " << (*it)[0] << ": no such column in the recording";
  }
  EXPECT_GE(curves, 40U);
  const std::regex time_axis(R"re(time_axis="([^"]*)")re");
  for (std::sregex_iterator it(layout.begin(), layout.end(), time_axis), end; it != end; ++it) {
    EXPECT_EQ((*it)[1], "time_s");
  }

  // The copy the tool writes loads the files by absolute path.
  const std::string local = read_file(dir + "/pj/layout.xml");
  std::size_t local_files = 0;
  const std::regex local_file(R"re(filename="([^"]+)")re");
  for (std::sregex_iterator it(local.begin(), local.end(), local_file), end; it != end; ++it) {
    ++local_files;
    EXPECT_TRUE(std::filesystem::path((*it)[1].str()).is_absolute()) << (*it)[1];
    EXPECT_TRUE(std::filesystem::exists((*it)[1].str())) << (*it)[1];
  }
  EXPECT_EQ(local_files, 18U);
}

TEST(PlotJugglerLayout, TheSplitToolRefusesAFolderThatIsNoRecording) {
  const std::string dir = scratch_dir("tools_plotjuggler_refuse");
  const RunResult missing =
      run({"/usr/bin/python3", kSplit, dir + "/nonexistent"}, 30s, dir + "/missing.log");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("no such folder"), std::string::npos) << missing.output;
  std::filesystem::create_directories(dir + "/bad");
  std::ofstream(dir + "/bad/JointState.csv") << "a,b\n1,2\n";
  const RunResult bad = run({"/usr/bin/python3", kSplit, dir + "/bad"}, 30s, dir + "/bad.log");
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("no receive_ns column"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace mrac::test
