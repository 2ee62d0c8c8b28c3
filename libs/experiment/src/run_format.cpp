#include "mrac/experiment/run_format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <utility>

#include "mrac/common/text.hpp"

namespace mrac::experiment {
namespace {

// The CSV's column groups, in order, and the record field each one holds.
constexpr std::array<std::pair<const char*, JointValues CycleRecord::*>, 8> kColumns{{
    {"theta_d_deg", &CycleRecord::theta_d_deg},
    {"theta_deg", &CycleRecord::theta_deg},
    {"e_deg", &CycleRecord::e_deg},
    {"u_v", &CycleRecord::u_v},
    {"k1", &CycleRecord::k1},
    {"k2", &CycleRecord::k2},
    {"phi", &CycleRecord::phi},
    {"d", &CycleRecord::d},
}};

std::string json_run(const RunEntry& run, bool extra) {
  std::string out = "{\"law\": ";
  out += json_string(run.law);
  out += ", \"speed\": " + json_string(run.speed);
  out += ", \"period_s\": " + json_number(run.period_s);
  out += ", \"rms_deg\": " + json_array(run.summary.rms_deg);
  out += ", \"rms_full_deg\": " + json_array(run.summary.rms_full_deg);
  out += ", \"max_abs_u_v\": " + json_array(run.summary.max_abs_u_v);
  if (extra) {
    out += ", \"variant\": " + json_string(run.variant);
    out += ", \"nominal_gain_scale\": " + json_number(run.nominal_gain_scale);
    out += ", \"nominal_damping_scale\": " + json_number(run.nominal_damping_scale);
  }
  return out + "}";
}

std::string json_runs(const std::vector<RunEntry>& runs, bool extra) {
  std::string out = "[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    out += (i > 0 ? ",\n    " : "\n    ") + json_run(runs[i], extra);
  }
  return out + (runs.empty() ? "]" : "\n  ]");
}

}  // namespace

std::string csv_header() {
  std::string header = "t_s";
  for (const auto& [name, field] : kColumns) {
    for (int j = 1; j <= kJointCount; ++j) {
      header += ',';
      header += name;
      header += '_';
      header += std::to_string(j);
    }
  }
  return header;
}

void write_csv(std::ostream& out, const std::vector<CycleRecord>& cycles) {
  out << csv_header() << '\n';
  std::string line;
  std::array<char, 32> text{};
  const auto append = [&](double value) {
    const auto [end, ec] = std::to_chars(text.data(), text.data() + text.size(), value);
    line.append(text.data(), ec == std::errc{} ? end : text.data());
  };
  for (const CycleRecord& record : cycles) {
    line.clear();
    append(record.t_s);
    for (const auto& [name, field] : kColumns) {
      for (double value : record.*field) {
        line += ',';
        append(value);
      }
    }
    line += '\n';
    out << line;
  }
}

std::string experiment_json(const std::string& scenario, const std::vector<RunEntry>& runs,
                            const std::vector<RunEntry>& extra_runs) {
  return "{\n  \"scenario\": " + json_string(scenario) +
         ",\n  \"runs\": " + json_runs(runs, false) +
         ",\n  \"extra_runs\": " + json_runs(extra_runs, true) + "\n}\n";
}

std::string experiment_json(const std::string& scenario, const ExperimentContext& context,
                            const std::vector<RunEntry>& runs,
                            const std::vector<RunEntry>& extra_runs) {
  std::string out = "{\n  \"scenario\": " + json_string(scenario);
  out += ",\n  \"robot\": " + json_string(context.robot);
  if (context.has_zn) {
    out += ",\n  \"zn\": {\"ku_v_per_deg\": " + json_array(context.zn_ku_v_per_deg) +
           ", \"tu_s\": " + json_array(context.zn_tu_s) + "}";
  }
  const auto table = [&](JointValues PaperRow::*values) {
    std::string rows = "{";
    for (std::size_t i = 0; i < context.paper.size(); ++i) {
      rows += (i > 0 ? ", " : "") + json_string(context.paper[i].law) + ": " +
              json_array(context.paper[i].*values);
    }
    return rows + "}";
  };
  out += ",\n  \"paper\": {\"table2\": " + table(&PaperRow::table2_deg) +
         ", \"table3\": " + table(&PaperRow::table3_deg) + "}";
  out += ",\n  \"runs\": " + json_runs(runs, false);
  out += ",\n  \"extra_runs\": " + json_runs(extra_runs, true) + "\n}\n";
  return out;
}

}  // namespace mrac::experiment
