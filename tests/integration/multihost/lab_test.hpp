#pragma once
/// The fixture of every multihost case: after the test body (its lab and runs destroyed), no
/// namespace of this process's prefix and no process of this build may be left.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "netns_lab.hpp"

namespace mrac::test {

class LabTest : public ::testing::Test {
 protected:
  void TearDown() override {
    const auto left = lab_namespaces("mh" + std::to_string(getpid()));
    EXPECT_TRUE(left.empty()) << "namespaces left behind: " << left.front();
    EXPECT_EQ(leftover_processes(), "") << "processes left behind";
  }
};

}  // namespace mrac::test
