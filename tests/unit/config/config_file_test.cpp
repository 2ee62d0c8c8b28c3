// Input that used to crash, hang or be read wrongly (docs/safety.md): complex and duplicate
// keys, files that are not regular files, oversize files, non-finite numbers.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>

#include "mrac/config/config_node.hpp"

namespace mrac::config {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// A fresh folder under the system temp folder, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "mrac_config_XXXXXX").string();
    path_ = mkdtemp(pattern.data()) != nullptr ? pattern : "";
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name, const std::string& text) const {
    const std::string path = path_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string error_of(const Result<ConfigNode>& node) {
  return node ? std::string("(loaded)") : node.error().message;
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' missing from: " << text;
}

TEST(ConfigFile, ComplexKeyIsANamedError) {
  const auto node = ConfigNode::parse("a: 1\n? [a, b]\n: 1\n", "test.yaml");
  ASSERT_FALSE(node.has_value());
  EXPECT_EQ(node.error().message,
            "test.yaml: <top>: line 2: a key must be a plain name, not a list or mapping");
}

TEST(ConfigFile, NestedComplexAndEmptyKeysAreNamedErrors) {
  expect_contains(error_of(ConfigNode::parse("joint:\n  ? {x: 1}\n  : 2\n", "t.yaml")),
                  "t.yaml: joint: line 2: a key must be a plain name");
  expect_contains(error_of(ConfigNode::parse("joint:\n  ~: 2\n", "t.yaml")),
                  "t.yaml: joint: line 2: a key must not be empty");
  expect_contains(error_of(ConfigNode::parse("a: &k x\n*k : 2\n", "t.yaml")),
                  "line 2: a key must not be an alias");
}

TEST(ConfigFile, KeysNeverThrowOnAComplexKey) {
  const ConfigNode root(YAML::Load("? [a, b]\n: 1\n"), "test.yaml", "");
  Result<std::vector<std::string>> keys = std::vector<std::string>{};
  EXPECT_NO_THROW(keys = root.keys());
  ASSERT_FALSE(keys.has_value());
  expect_contains(keys.error().message, "test.yaml: <top>: a key must be a plain name");
  Result<void> allowed;
  EXPECT_NO_THROW(allowed = root.allow_only({"a"}));
  EXPECT_FALSE(allowed.has_value());
}

TEST(ConfigFile, DuplicateKeyIsANamedError) {
  const auto node = ConfigNode::parse("a: 1\nb: 2\na: 3\n", "test.yaml");
  ASSERT_FALSE(node.has_value());
  EXPECT_EQ(node.error().message, "test.yaml: a: duplicate key (line 3; first at line 1)");
}

TEST(ConfigFile, DuplicateSectionIsANamedError) {
  const auto node =
      ConfigNode::parse("arm:\n  mass_kg: 1\ndrives:\n  x: 1\narm:\n  mass_kg: 2\n", "r.yaml");
  ASSERT_FALSE(node.has_value());
  EXPECT_EQ(node.error().message, "r.yaml: arm: duplicate key (line 5; first at line 1)");
}

TEST(ConfigFile, DuplicateKeyDeepInAListIsNamedWithItsPath) {
  const auto node = ConfigNode::parse(
      "joints:\n  - id: 1\n    pid: {kp: 1, kd: 2}\n  - id: 2\n    pid: {kp: 1, kp: 3}\n",
      "c.yaml");
  ASSERT_FALSE(node.has_value());
  EXPECT_EQ(node.error().message,
            "c.yaml: joints[1].pid.kp: duplicate key (line 5; first at line 5)");
}

TEST(ConfigFile, SameKeyInDifferentMappingsIsFine) {
  const auto node = ConfigNode::parse("a:\n  x: 1\nb:\n  x: 2\nl:\n  - {x: 1}\n  - {x: 2}\n", "t");
  EXPECT_TRUE(node.has_value()) << error_of(node);
}

TEST(ConfigFile, SyntaxErrorWinsOverAKeyError) {
  // yaml-cpp reads an unclosed "[[" as a list holding a mapping with a list for a key.
  expect_contains(error_of(ConfigNode::parse("a: [[[[\n", "t.yaml")),
                  "t.yaml: invalid YAML at line 2: end of sequence flow not found");
  expect_contains(error_of(ConfigNode::parse("a: " + std::string(3000, '[') + "\n", "t.yaml")),
                  "t.yaml: invalid YAML at line 2: lists or mappings nested more than 500 deep");
}

TEST(ConfigFile, DirectoryIsRefused) {
  const TempDir dir;
  const auto node = ConfigNode::load_file(dir.path());
  ASSERT_FALSE(node.has_value());
  EXPECT_EQ(node.error().message, dir.path() + ": is a directory, not a regular file");
}

TEST(ConfigFile, FifoIsRefusedWithoutBlocking) {
  const TempDir dir;
  const std::string fifo = dir.path() + "/robot.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  auto loading = std::async(std::launch::async, [&] { return ConfigNode::load_file(fifo); });
  const bool returned = loading.wait_for(2s) == std::future_status::ready;
  if (!returned) {  // it blocks in open(): be its writer once, so that the test ends
    const int writer = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (writer >= 0) {
      close(writer);
    }
  }
  const auto node = loading.get();
  EXPECT_TRUE(returned) << "load_file() blocked on a FIFO";
  EXPECT_EQ(error_of(node), fifo + ": is a FIFO, not a regular file");
}

TEST(ConfigFile, DeviceIsRefused) {
  EXPECT_EQ(error_of(ConfigNode::load_file("/dev/zero")),
            "/dev/zero: is a character device, not a regular file");
}

TEST(ConfigFile, MissingFileIsNamed) {
  expect_contains(error_of(ConfigNode::load_file("/nonexistent/robot.yaml")),
                  "/nonexistent/robot.yaml: cannot open the file (missing or unreadable)");
}

TEST(ConfigFile, FileAtTheSizeLimitLoads) {
  const TempDir dir;
  std::string text = "a: 1\n";
  text += "#" + std::string(kMaxConfigFileBytes - text.size() - 2, 'x') + "\n";
  ASSERT_EQ(text.size(), kMaxConfigFileBytes);
  const auto node = ConfigNode::load_file(dir.file("limit.yaml", text));
  EXPECT_TRUE(node.has_value()) << error_of(node);
}

TEST(ConfigFile, OversizeFileIsRefusedNamingItsSizeAndTheLimit) {
  const TempDir dir;
  const std::string file =
      dir.file("big.yaml", "a: 1\n#" + std::string(kMaxConfigFileBytes - 6, 'x') + "\n");
  EXPECT_EQ(error_of(ConfigNode::load_file(file)),
            file + ": the file is 1048577 bytes, over the limit of 1048576 bytes");
  EXPECT_EQ(error_of(ConfigNode::parse(std::string(kMaxConfigFileBytes + 1, ' '), "text")),
            "text: the text is 1048577 bytes, over the limit of 1048576 bytes");
}

TEST(ConfigFile, TenMegabyteListIsRefusedQuickly) {
  const TempDir dir;
  std::string text = "big: [";
  while (text.size() < 10'000'000) {
    text += "0, ";
  }
  text += "0]\n";
  const std::string file = dir.file("list.yaml", text);
  const auto start = std::chrono::steady_clock::now();
  const auto node = ConfigNode::load_file(file);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("CONFIG_MEASURE ten_megabyte_list refused_after %.3f ms\n", ms);
  expect_contains(error_of(node), "over the limit of 1048576 bytes");
  EXPECT_LT(ms, 1000.0);
}

TEST(ConfigFile, NonFiniteNumbersAreNamed) {
  const auto node = ConfigNode::parse(
      "a: .nan\nb: .inf\nc: -.inf\nd: .NaN\nlist: [1, .inf]\nn: .nan\n", "test.yaml");
  ASSERT_TRUE(node.has_value()) << error_of(node);
  for (const char* key : {"a", "b", "c", "d"}) {
    auto value = node->number(key, -1e300, 1e300);
    ASSERT_FALSE(value.has_value()) << key;
    expect_contains(value.error().message, std::string("test.yaml: ") + key + ": '");
    expect_contains(value.error().message, "' is not a finite number");
    EXPECT_FALSE(node->number_or(key, 1.0).has_value()) << key;
  }
  auto list = node->numbers("list", 2);
  ASSERT_FALSE(list.has_value());
  EXPECT_EQ(list.error().message, "test.yaml: list[1]: '.inf' is not a finite number");
  auto whole = node->integer("n");
  ASSERT_FALSE(whole.has_value());
  EXPECT_EQ(whole.error().message, "test.yaml: n: '.nan' is not a whole number");
}

}  // namespace
}  // namespace mrac::config
