#include "csv_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace mrac::recorder {
namespace {

const std::string kHeader = "receive_ns,writer_id,writer_sequence,joint_id,seq,text";
const IdColumns kColumns{"joint_id", "seq"};

class CsvFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mrac_csv_file_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "Topic.csv").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void write_text(const std::string& text) const { std::ofstream(path_, std::ios::trunc) << text; }
  std::string read_text() const {
    std::ifstream in(path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  Result<CsvFile> reopen(std::vector<SampleIds>& rows) const {
    return reopen_csv(path_, kHeader, kColumns, [&](const SampleIds& ids) { rows.push_back(ids); });
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(CsvFileTest, CreateTruncatesAndWritesTheHeader) {
  write_text("old rows\n1,2,3\n");
  auto file = create_csv(path_, kHeader);
  ASSERT_TRUE(file.has_value()) << file.error().message;
  close(file->fd);
  EXPECT_EQ(read_text(), kHeader + "\n");
}

TEST_F(CsvFileTest, ReopenReadsEveryRowBackAndAppendsAfterThem) {
  write_text(kHeader + "\n100,7,1,2,11,\"a\"\n200,7,2,2,12,\"b\"\n300,8,5,3,12,\"c\"\n");
  std::vector<SampleIds> rows;
  auto file = reopen(rows);
  ASSERT_TRUE(file.has_value()) << file.error().message;
  EXPECT_EQ(file->rows, 3u);
  EXPECT_EQ(file->partial_bytes, 0u);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].receive_ns, 200);
  EXPECT_EQ(rows[1].writer_id, 7u);
  EXPECT_EQ(rows[1].writer_sequence, 2);
  EXPECT_EQ(rows[1].joint_id, 2u);
  EXPECT_TRUE(rows[1].has_sequence);
  EXPECT_EQ(rows[1].sequence, 12u);
  EXPECT_EQ(rows[2].writer_id, 8u);
  const std::string more = "400,8,6,3,13,\"d\"\n";
  ASSERT_EQ(write_all(file->fd, more.data(), more.size()), more.size());
  close(file->fd);
  EXPECT_EQ(read_text(),
            kHeader + "\n100,7,1,2,11,\"a\"\n200,7,2,2,12,\"b\"\n300,8,5,3,12,\"c\"\n" + more);
}

TEST_F(CsvFileTest, AQuotedFieldMayHoldCommasNewlinesAndQuotes) {
  write_text(kHeader + "\n100,7,1,2,11,\"x, \"\"y\"\"\nz\"\n200,7,2,2,12,\"\"\n");
  std::vector<SampleIds> rows;
  auto file = reopen(rows);
  ASSERT_TRUE(file.has_value()) << file.error().message;
  close(file->fd);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].writer_sequence, 2);
  EXPECT_EQ(file->partial_bytes, 0u);
}

TEST_F(CsvFileTest, OnlyAPartialLastRowIsCut) {
  const std::string whole = kHeader + "\n100,7,1,2,11,\"a\"\n";
  write_text(whole + "200,7,2,2,1");  // a write cut short by a SIGKILL
  std::vector<SampleIds> rows;
  auto file = reopen(rows);
  ASSERT_TRUE(file.has_value()) << file.error().message;
  close(file->fd);
  EXPECT_EQ(rows.size(), 1u);
  EXPECT_EQ(file->partial_bytes, 11u);
  EXPECT_EQ(read_text(), whole);
}

TEST_F(CsvFileTest, AnotherHeaderIsAnErrorAndTheFileIsLeftAlone) {
  const std::string other = "receive_ns,writer_id,joint_id\n1,2,3\n";
  write_text(other);
  std::vector<SampleIds> rows;
  auto file = reopen(rows);
  ASSERT_FALSE(file.has_value());
  EXPECT_NE(file.error().message.find("other columns"), std::string::npos) << file.error().message;
  EXPECT_EQ(read_text(), other);
}

TEST_F(CsvFileTest, AMissingEmptyOrHeaderOnlyFileGetsTheHeader) {
  std::vector<SampleIds> rows;
  for (const std::string& text : {std::string(), kHeader.substr(0, 10), std::string("-")}) {
    if (text == "-") {
      std::filesystem::remove(path_);
    } else {
      write_text(text);
    }
    auto file = reopen(rows);
    ASSERT_TRUE(file.has_value()) << file.error().message;
    close(file->fd);
    EXPECT_EQ(read_text(), kHeader + "\n") << "from '" << text << "'";
    EXPECT_EQ(file->rows, 0u);
  }
  EXPECT_TRUE(rows.empty());
}

TEST_F(CsvFileTest, AnUnreadableRowIsKeptAndCountedNotFed) {
  write_text(kHeader + "\n100,7,1,2,11,\"a\"\nnot,a,row\n300,7,3,2,13,\"c\"\n");
  std::vector<SampleIds> rows;
  auto file = reopen(rows);
  ASSERT_TRUE(file.has_value()) << file.error().message;
  close(file->fd);
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_EQ(file->unreadable_rows, 1u);
  EXPECT_NE(read_text().find("not,a,row\n"), std::string::npos);
}

}  // namespace
}  // namespace mrac::recorder
