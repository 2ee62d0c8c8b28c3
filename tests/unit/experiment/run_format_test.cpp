#include "mrac/experiment/run_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace mrac::experiment {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, separator);) {
    items.push_back(item);
  }
  return items;
}

RunSummary example_summary() {
  return {.rms_deg = {0.5, 0.25, 0.125, 1.0},
          .rms_full_deg = {1.5, 2.0, 3.0, 4.0},
          .max_abs_u_v = {0.2, 0.3, 0.4, 5.0}};
}

TEST(CsvHeader, HasTheColumnsOfIssue3InOrder) {
  const std::vector<std::string> columns = split(csv_header(), ',');

  ASSERT_EQ(columns.size(), 33U);
  EXPECT_EQ(columns[0], "t_s");
  EXPECT_EQ(columns[1], "theta_d_deg_1");
  EXPECT_EQ(columns[4], "theta_d_deg_4");
  EXPECT_EQ(columns[5], "theta_deg_1");
  EXPECT_EQ(columns[9], "e_deg_1");
  EXPECT_EQ(columns[13], "u_v_1");
  EXPECT_EQ(columns[17], "k1_1");
  EXPECT_EQ(columns[21], "k2_1");
  EXPECT_EQ(columns[25], "phi_1");
  EXPECT_EQ(columns[29], "d_1");
  EXPECT_EQ(columns[32], "d_4");
}

TEST(WriteCsv, OneRowPerCycleWithTheValuesInHeaderOrder) {
  CycleRecord record;
  record.t_s = 0.01;
  record.theta_d_deg = {1.0, 2.0, 3.0, 4.0};
  record.theta_deg[1] = 2.0035;
  record.e_deg[1] = 0.0035;
  record.u_v[3] = -0.125;
  record.k1[0] = -0.0402;
  record.d[3] = 0.5;
  std::ostringstream out;

  write_csv(out, {CycleRecord{}, record});

  const std::vector<std::string> lines = split(out.str(), '\n');
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0], csv_header());
  const std::vector<std::string> cells = split(lines[2], ',');
  ASSERT_EQ(cells.size(), 33U);
  EXPECT_DOUBLE_EQ(std::stod(cells[0]), 0.01);
  EXPECT_DOUBLE_EQ(std::stod(cells[3]), 3.0);
  EXPECT_DOUBLE_EQ(std::stod(cells[6]), 2.0035);
  EXPECT_DOUBLE_EQ(std::stod(cells[10]), 0.0035);
  EXPECT_DOUBLE_EQ(std::stod(cells[16]), -0.125);
  EXPECT_DOUBLE_EQ(std::stod(cells[17]), -0.0402);
  EXPECT_DOUBLE_EQ(std::stod(cells[32]), 0.5);
}

TEST(ExperimentJson, FollowsTheSchemaOfIssue3) {
  const RunEntry run{.law = "mrac_dr",
                     .speed = "slow",
                     .period_s = 20.0,
                     .summary = example_summary(),
                     .variant = "",
                     .nominal_gain_scale = 1.0,
                     .nominal_damping_scale = 1.0};
  RunEntry extra = run;
  extra.speed = "fast";
  extra.period_s = 10.0;
  extra.variant = "nominal K0+30% a0-30%";
  extra.nominal_gain_scale = 1.3;
  extra.nominal_damping_scale = 0.7;

  const std::string json = experiment_json("paper", {run}, {extra});

  EXPECT_EQ(json,
            "{\n"
            "  \"scenario\": \"paper\",\n"
            "  \"runs\": [\n"
            "    {\"law\": \"mrac_dr\", \"speed\": \"slow\", \"period_s\": 20, "
            "\"rms_deg\": [0.5, 0.25, 0.125, 1], \"rms_full_deg\": [1.5, 2, 3, 4], "
            "\"max_abs_u_v\": [0.2, 0.3, 0.4, 5]}\n"
            "  ],\n"
            "  \"extra_runs\": [\n"
            "    {\"law\": \"mrac_dr\", \"speed\": \"fast\", \"period_s\": 10, "
            "\"rms_deg\": [0.5, 0.25, 0.125, 1], \"rms_full_deg\": [1.5, 2, 3, 4], "
            "\"max_abs_u_v\": [0.2, 0.3, 0.4, 5], "
            "\"variant\": \"nominal K0+30% a0-30%\", \"nominal_gain_scale\": 1.3, "
            "\"nominal_damping_scale\": 0.7}\n"
            "  ]\n"
            "}\n");
}

TEST(ExperimentJson, CarriesTheRobotTheZnResultAndThePapersTables) {
  const RunEntry run{.law = "pid_zn",
                     .speed = "slow",
                     .period_s = 20.0,
                     .summary = example_summary(),
                     .variant = "",
                     .nominal_gain_scale = 1.0,
                     .nominal_damping_scale = 1.0};
  ExperimentContext context{.robot = "deploy/robots/arm4.yaml",
                            .has_zn = true,
                            .zn_ku_v_per_deg = {0.9, 0.3, 0.25, 0.2},
                            .zn_tu_s = {0.09, 0.19, 0.21, 0.1},
                            .paper = {{.law = "pid",
                                       .table2_deg = {0.6125, 0.4219, 0.5584, 0.547},
                                       .table3_deg = {1.238, 0.8374, 1.1138, 0.963}},
                                      {.law = "mrac",
                                       .table2_deg = {0.196, 0.1458, 0.1701, 0.1687},
                                       .table3_deg = {0.3156, 0.1448, 0.2724, 0.2321}}}};

  const std::string json = experiment_json("paper", context, {run}, {});

  EXPECT_EQ(
      json,
      "{\n"
      "  \"scenario\": \"paper\",\n"
      "  \"robot\": \"deploy/robots/arm4.yaml\",\n"
      "  \"zn\": {\"ku_v_per_deg\": [0.9, 0.3, 0.25, 0.2], \"tu_s\": [0.09, 0.19, 0.21, 0.1]},\n"
      "  \"paper\": {\"table2\": {\"pid\": [0.6125, 0.4219, 0.5584, 0.547], "
      "\"mrac\": [0.196, 0.1458, 0.1701, 0.1687]}, \"table3\": {\"pid\": "
      "[1.238, 0.8374, 1.1138, 0.963], \"mrac\": [0.3156, 0.1448, 0.2724, 0.2321]}},\n"
      "  \"runs\": [\n"
      "    {\"law\": \"pid_zn\", \"speed\": \"slow\", \"period_s\": 20, "
      "\"rms_deg\": [0.5, 0.25, 0.125, 1], \"rms_full_deg\": [1.5, 2, 3, 4], "
      "\"max_abs_u_v\": [0.2, 0.3, 0.4, 5]}\n"
      "  ],\n"
      "  \"extra_runs\": []\n"
      "}\n");
  context.has_zn = false;
  EXPECT_EQ(experiment_json("paper", context, {}, {}).find("\"zn\""), std::string::npos);
}

TEST(ExperimentJson, EmptyListsAndNonFiniteNumbersStayValidJson) {
  RunEntry diverged{.law = "tde_ntsm",
                    .speed = "fast",
                    .period_s = 10.0,
                    .summary = example_summary(),
                    .variant = "",
                    .nominal_gain_scale = 1.0,
                    .nominal_damping_scale = 1.0};
  diverged.summary.rms_deg[3] = std::nan("");
  diverged.summary.rms_full_deg[0] = INFINITY;

  const std::string json = experiment_json("payload", {diverged}, {});

  EXPECT_NE(json.find("\"rms_deg\": [0.5, 0.25, 0.125, null]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"rms_full_deg\": [null, 2, 3, 4]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"extra_runs\": []"), std::string::npos) << json;
  EXPECT_EQ(json.find("variant"), std::string::npos) << json;
}

}  // namespace
}  // namespace mrac::experiment
