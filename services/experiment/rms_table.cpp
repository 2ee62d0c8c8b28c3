#include "rms_table.hpp"

#include <string>

namespace mrac::experiment {
namespace {

void print_row(std::FILE* out, const std::string& label, const JointValues& values) {
  std::fprintf(out, "  %-34s", label.c_str());
  for (double v : values) {
    std::fprintf(out, " %8.4f", v);
  }
  std::fprintf(out, "\n");
}

}  // namespace

void print_rms_table(std::FILE* out, const Scenario& scenario, const std::vector<RunEntry>& runs,
                     const std::vector<RunEntry>& extra_runs) {
  std::fprintf(out, "scenario %s: period %g s, %g s; RMS tracking error [deg] over t > %g s",
               scenario.name.c_str(), scenario.control_period_s, scenario.duration_s,
               scenario.window_start_s);
  if (scenario.payload) {
    std::fprintf(out, ", +%g kg at t = %g s", scenario.payload->mass_kg, scenario.payload->time_s);
  }
  std::fprintf(out, "\n");
  for (const Speed& speed : kSpeeds) {
    std::fprintf(out, "\n%s (T = %g s)%*s  joint 1  joint 2  joint 3  joint 4\n", speed.name,
                 speed.trajectory_period_s, 18, "");
    for (const RunEntry& run : runs) {
      if (run.speed != speed.name) {
        continue;
      }
      print_row(out, run.law, run.summary.rms_deg);
      print_row(out, "  (full run)", run.summary.rms_full_deg);
      print_row(out, "  (max |u| V)", run.summary.max_abs_u_v);
      const auto law = control::parse_law_id(run.law);
      // The paper has no payload run; its Tables 2 and 3 are the reference for the others.
      const auto paper = law && !scenario.payload ? paper_rms_deg(*law, speed) : std::nullopt;
      if (paper) {
        const bool slow = speed.trajectory_period_s > 15.0;
        print_row(out, std::string("  paper, Table ") + (slow ? "2" : "3"), *paper);
      }
    }
    for (const RunEntry& run : extra_runs) {
      if (run.speed == speed.name) {
        print_row(out, run.law + " " + run.variant, run.summary.rms_deg);
      }
    }
  }
}

}  // namespace mrac::experiment
