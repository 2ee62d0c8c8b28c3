#include "run_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "csv_table.hpp"
#include "mrac/common/units.hpp"

namespace mrac::report {
namespace {

struct Columns {
  std::size_t joint, seq;
};

Result<Columns> key_columns(const CsvTable& t) {
  auto joint = t.column("joint_id");
  auto seq = t.column("seq");
  if (!joint) {
    return std::unexpected(joint.error());
  }
  if (!seq) {
    return std::unexpected(seq.error());
  }
  return Columns{*joint, *seq};
}

bool joint_index(double joint_id, std::size_t& index) {
  if (!(joint_id >= 1 && joint_id <= kJoints)) {
    return false;
  }
  index = static_cast<std::size_t>(joint_id) - 1;
  return true;
}

}  // namespace

Result<std::vector<CycleRow>> load_run(const std::string& dir, double period_s, double duration_s) {
  auto states = CsvTable::load(dir + "/JointState.csv");
  auto setpoints = CsvTable::load(dir + "/JointSetpoint.csv");
  auto commands = CsvTable::load(dir + "/JointCommand.csv");
  for (const auto* t : {&states, &setpoints, &commands}) {
    if (!*t) {
      return std::unexpected(t->error());
    }
  }
  auto sk = key_columns(*states);
  auto pk = key_columns(*setpoints);
  auto ck = key_columns(*commands);
  auto s_pos = states->column("position_rad");
  auto s_flags = states->column("flags");
  auto p_pos = setpoints->column("position_rad");
  auto c_volt = commands->column("voltage_v");
  for (const Error* e : {sk ? nullptr : &sk.error(), pk ? nullptr : &pk.error(),
                         ck ? nullptr : &ck.error(), s_pos ? nullptr : &s_pos.error(),
                         s_flags ? nullptr : &s_flags.error(), p_pos ? nullptr : &p_pos.error(),
                         c_volt ? nullptr : &c_volt.error()}) {
    if (e != nullptr) {
      return std::unexpected(*e);
    }
  }
  // seq0: the first cycle with every drive enabled (JointState flag bit 1).
  double seq0 = std::numeric_limits<double>::infinity();
  for (const auto& r : states->rows()) {
    if ((static_cast<std::uint64_t>(r[*s_flags]) & 2U) != 0) {
      seq0 = std::min(seq0, r[sk->seq]);
    }
  }
  if (!std::isfinite(seq0)) {
    return fail(dir + "/JointState.csv: no cycle with every drive enabled (flag bit 1)");
  }
  // The recording must show the drives being enabled; one that starts with them enabled
  // joined late (slow discovery), and t = 0 would be a later cycle than seq0.
  double first_seq = seq0;
  for (const auto& r : states->rows()) {
    first_seq = std::min(first_seq, r[sk->seq]);
  }
  if (first_seq >= seq0) {
    return fail(dir + "/JointState.csv: the recording starts at cycle " +
                std::to_string(std::llround(first_seq)) +
                " with every drive already enabled: the recorder joined after the arm started, "
                "so the run's start (seq0) is unknown");
  }
  const auto cycles = static_cast<std::size_t>(std::llround(duration_s / period_s)) + 1;
  std::vector<CycleRow> rows(cycles);
  for (std::size_t n = 0; n < cycles; ++n) {
    rows[n].t_s = static_cast<double>(n) * period_s;
  }
  const auto cycle_of = [&](double seq, std::size_t& n) {
    const double offset = seq - seq0;
    if (!(offset >= 0) || offset >= static_cast<double>(cycles)) {
      return false;
    }
    n = static_cast<std::size_t>(offset);
    return true;
  };
  std::size_t n = 0, j = 0;
  for (const auto& r : states->rows()) {
    if (cycle_of(r[sk->seq], n) && joint_index(r[sk->joint], j)) {
      rows[n].theta_deg[j] = deg_from_rad(r[*s_pos]);
      rows[n].have_state[j] = true;
    }
  }
  for (const auto& r : setpoints->rows()) {
    if (cycle_of(r[pk->seq], n) && joint_index(r[pk->joint], j)) {
      rows[n].theta_d_deg[j] = deg_from_rad(r[*p_pos]);
      rows[n].have_setpoint[j] = true;
    }
  }
  for (const auto& r : commands->rows()) {
    if (cycle_of(r[ck->seq], n) && joint_index(r[ck->joint], j)) {
      rows[n].u_v[j] = r[*c_volt];
      rows[n].have_command[j] = true;
    }
  }
  // Adaptive parameters (ControllerStatus, 20 Hz): held between samples.
  if (auto status = CsvTable::load(dir + "/ControllerStatus.csv")) {
    auto stk = key_columns(*status);
    auto k1 = status->column("k1");
    auto k2 = status->column("k2");
    auto phi = status->column("phi");
    auto d = status->column("disturbance_estimate_v");
    if (stk && k1 && k2 && phi && d) {
      std::map<double, const std::vector<double>*> by_seq[kJoints];
      for (const auto& r : status->rows()) {
        if (joint_index(r[stk->joint], j)) {
          by_seq[j][r[stk->seq]] = &r;
        }
      }
      for (j = 0; j < kJoints; ++j) {
        const std::vector<double>* last = nullptr;
        auto it = by_seq[j].begin();
        for (n = 0; n < cycles; ++n) {
          while (it != by_seq[j].end() && it->first <= seq0 + static_cast<double>(n)) {
            last = it->second;
            ++it;
          }
          if (last != nullptr) {
            rows[n].k1[j] = (*last)[*k1];
            rows[n].k2[j] = (*last)[*k2];
            rows[n].phi[j] = (*last)[*phi];
            rows[n].d[j] = (*last)[*d];
          }
        }
      }
    }
  }
  for (auto& row : rows) {
    for (j = 0; j < kJoints; ++j) {
      row.e_deg[j] = row.theta_deg[j] - row.theta_d_deg[j];
    }
  }
  return rows;
}

RunSummary summarise(const std::vector<CycleRow>& rows, double window_start_s) {
  RunSummary out;
  std::array<double, kJoints> sum{}, sum_full{};
  std::size_t count = 0, count_full = 0;
  for (const auto& row : rows) {
    bool complete = true;
    for (std::size_t j = 0; j < kJoints; ++j) {
      complete &= row.have_state[j] && row.have_setpoint[j] && row.have_command[j];
    }
    if (!complete) {
      ++out.incomplete_cycles;
      continue;
    }
    ++count_full;
    const bool in_window = row.t_s > window_start_s;
    count += in_window ? 1 : 0;
    for (std::size_t j = 0; j < kJoints; ++j) {
      sum_full[j] += row.e_deg[j] * row.e_deg[j];
      sum[j] += in_window ? row.e_deg[j] * row.e_deg[j] : 0.0;
      out.max_abs_u_v[j] = std::max(out.max_abs_u_v[j], std::abs(row.u_v[j]));
    }
  }
  out.cycles = count_full;
  for (std::size_t j = 0; j < kJoints; ++j) {
    out.rms_deg[j] = count > 0 ? std::sqrt(sum[j] / static_cast<double>(count)) : std::nan("");
    out.rms_full_deg[j] =
        count_full > 0 ? std::sqrt(sum_full[j] / static_cast<double>(count_full)) : std::nan("");
  }
  return out;
}

Result<void> write_run_csv(const std::vector<CycleRow>& rows, const std::string& path) {
  std::ofstream out(path);
  if (!out) {
    return fail("cannot write " + path);
  }
  out << "t_s";
  for (const char* name : {"theta_d_deg", "theta_deg", "e_deg", "u_v", "k1", "k2", "phi", "d"}) {
    for (int j = 1; j <= kJoints; ++j) {
      out << "," << name << "_" << j;
    }
  }
  out << "\n";
  out.precision(10);
  for (const auto& row : rows) {
    out << row.t_s;
    for (const auto* field : {&row.theta_d_deg, &row.theta_deg, &row.e_deg, &row.u_v, &row.k1,
                              &row.k2, &row.phi, &row.d}) {
      for (double v : *field) {
        out << "," << v;
      }
    }
    out << "\n";
  }
  return {};
}

}  // namespace mrac::report
