#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "adaptation_variants.hpp"
#include "montecarlo_results.hpp"
#include "mrac/common/text.hpp"

namespace mrac::experiment {

namespace {

// Linear interpolation between order statistics.
double quantile(std::vector<double> values, double q) {
  if (values.empty()) {
    return std::nan("");
  }
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto low = static_cast<std::size_t>(std::floor(at));
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (at - static_cast<double>(low)) * (values[high] - values[low]);
}

struct Stats {
  JointValues median{}, p90{}, max{};
  int diverged = 0;
  int runs = 0;
};

Stats stats(const std::vector<PlantResult>& plants, std::size_t law, std::size_t speed,
            bool feasible_only = false) {
  Stats out;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    std::vector<double> rms;
    for (const PlantResult& p : plants) {
      const LawRun& r = p.runs[law][speed];
      if (r.ran && (p.feasible[speed] || !feasible_only)) {
        // A diverged run's RMS may be huge or NaN; it enters as +inf so it sorts last.
        rms.push_back(std::isfinite(r.rms_deg[j]) ? r.rms_deg[j] : INFINITY);
      }
    }
    out.median[j] = quantile(rms, 0.5);
    out.p90[j] = quantile(rms, 0.9);
    out.max[j] = rms.empty() ? std::nan("") : *std::max_element(rms.begin(), rms.end());
  }
  for (const PlantResult& p : plants) {
    const LawRun& r = p.runs[law][speed];
    const bool counted = r.ran && (p.feasible[speed] || !feasible_only);
    out.runs += counted ? 1 : 0;
    out.diverged += counted && r.diverged ? 1 : 0;
  }
  return out;
}

}  // namespace

/// {law: {speed: {"median_deg", "p90_deg", "max_deg", "diverged", "runs"}}} (docs/experiment.md).
std::string summary_json(const std::vector<PlantResult>& plants, bool feasible_only) {
  std::string json = "{";
  for (std::size_t l = 0; l < kLawCount; ++l) {
    json += std::string(l > 0 ? ", " : "") + "\"" + kLaws[l].name + "\": {";
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const Stats st = stats(plants, l, s, feasible_only);
      json += std::string(s > 0 ? ", " : "") + "\"" + kSpeeds[s].name +
              "\": {\"median_deg\": " + json_array(st.median, 6) +
              ", \"p90_deg\": " + json_array(st.p90, 6) +
              ", \"max_deg\": " + json_array(st.max, 6) +
              ", \"diverged\": " + std::to_string(st.diverged) +
              ", \"runs\": " + std::to_string(st.runs) + "}";
    }
    json += "}";
  }
  return json + "}";
}

namespace {

// ", \"onset\": {...}" of the joint that diverged first, or "" when none did.
std::string onset_json(const LawRun& r) {
  if (r.first_joint < 0) {
    return "";
  }
  const DivergenceOnset& o = r.onset[static_cast<std::size_t>(r.first_joint)];
  return ", \"onset\": {\"joint\": " + std::to_string(r.first_joint + 1) +
         ", \"cause\": " + json_string(onset_cause_name(o.cause)) +
         ", \"diverged_at_s\": " + json_number(o.diverged_at_s, 4) +
         ", \"saturated_at_s\": " + json_number(o.saturated_at_s, 4) +
         ", \"saturated_s\": " + json_number(o.saturated_s, 4) +
         ", \"oscillation_hz\": " + json_number(o.oscillation_hz, 4) +
         ", \"oscillation_growth\": " + json_number(o.oscillation_growth, 4) + "}";
}

}  // namespace

std::string plant_json(const PlantResult& p) {
  std::string json =
      "{\"index\": " + std::to_string(p.index) + ", \"draw\": " + draw_json(p.draw) +
      ", \"nominal_source\": " +
      json_string(p.commissioned ? "commissioned" : "datasheet (commissioning failed)") +
      ", \"commissioning_error\": " + json_string(p.commissioning_error);
  if (p.commissioned) {
    json += ", \"commissioned\": {\"gain_deg_s2_per_v\": " + json_array(p.gain, 6) +
            ", \"gain_stderr\": " + json_array(p.gain_stderr, 6) +
            ", \"damping_per_s\": " + json_array(p.damping, 6) +
            ", \"damping_stderr\": " + json_array(p.damping_stderr, 6) +
            ", \"gravity_stiffness_per_s2\": " + json_array(p.gravity, 6) + "}";
  }
  json += ", \"true_linearised\": {\"gain_deg_s2_per_v\": " + json_array(p.true_gain, 6) +
          ", \"damping_per_s\": " + json_array(p.true_damping, 6) + "}";
  json += ", \"gravity_load\": " + json_array(p.gravity_load, 6) +
          ", \"torque_load\": {\"slow\": " + json_array(p.torque_load[0], 6) +
          ", \"fast\": " + json_array(p.torque_load[1], 6) + "}" +
          ", \"feasible\": {\"slow\": " + (p.feasible[0] ? "true" : "false") +
          ", \"fast\": " + (p.feasible[1] ? "true" : "false") + "}";
  json += ", \"zn\": {\"ku_v_per_deg\": " + json_array(p.zn_ku, 6) +
          ", \"tu_s\": " + json_array(p.zn_tu, 6) + ", \"error\": " + json_string(p.zn_error) +
          "}, \"runs\": {";
  for (std::size_t l = 0; l < kLawCount; ++l) {
    json += std::string(l > 0 ? ", " : "") + "\"" + kLaws[l].name + "\": {";
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const LawRun& r = p.runs[l][s];
      json += std::string(s > 0 ? ", " : "") + "\"" + kSpeeds[s].name +
              "\": {\"ran\": " + (r.ran ? "true" : "false") +
              ", \"rms_deg\": " + json_array(r.rms_deg, 6) +
              ", \"max_abs_error_deg\": " + json_array(r.max_abs_error_deg, 6) +
              ", \"diverged\": " + (r.diverged ? "true" : "false") + onset_json(r) +
              ", \"error\": " + json_string(r.error) + "}";
    }
    json += "}";
  }
  return json + "}}";
}

namespace {

std::size_t law_index(const char* name) {
  for (std::size_t l = 0; l < kLawCount; ++l) {
    if (std::string(kLaws[l].name) == name) {
      return l;
    }
  }
  return 0;
}

/// The arms that break target 1 on one joint and speed: mrac_dr's RMS above the better of
/// pid_zn and tde_ntsm, worst ratio first, with what was drawn for that joint.
void print_breakers(const std::vector<PlantResult>& plants, std::size_t speed, std::size_t j,
                    bool feasible_only) {
  struct Breaker {
    double ratio;
    const PlantResult* plant;
  };
  std::vector<Breaker> breakers;
  const std::size_t dr = law_index("mrac_dr");
  const std::size_t zn = law_index("pid_zn");
  const std::size_t tde = law_index("tde_ntsm");
  for (const PlantResult& p : plants) {
    const LawRun& r = p.runs[dr][speed];
    if (feasible_only && !p.feasible[speed]) {
      continue;
    }
    double best = INFINITY;
    for (std::size_t other : {zn, tde}) {
      if (p.runs[other][speed].ran) {
        best = std::min(best, p.runs[other][speed].rms_deg[j]);
      }
    }
    if (r.ran && !(r.rms_deg[j] <= best)) {
      breakers.push_back({r.rms_deg[j] / best, &p});
    }
  }
  std::sort(breakers.begin(), breakers.end(),
            [](const Breaker& a, const Breaker& b) { return a.ratio > b.ratio; });
  std::printf("      %zu arms have mrac_dr above min(pid_zn, tde_ntsm); worst:\n", breakers.size());
  for (std::size_t k = 0; k < std::min<std::size_t>(breakers.size(), 4); ++k) {
    const PlantResult& p = *breakers[k].plant;
    std::array<char, 64> k_error{};
    if (p.commissioned) {
      std::snprintf(k_error.data(), k_error.size(), "commissioned K %+.0f%% of the true K",
                    100.0 * (p.gain[j] / p.true_gain[j] - 1.0));
    } else {
      std::snprintf(k_error.data(), k_error.size(), "not commissioned (datasheet model)");
    }
    std::printf(
        "        arm %3d: x%.1f; K x%.2f, mass x%.2f, inertia x%.2f, friction x%.2f, dead time "
        "x%.2f, noise %.3f deg, payload %.2f kg%s; gravity load %.2f; %s\n",
        p.index, breakers[k].ratio, p.draw.motor_gain_scale[j], p.draw.link_mass_scale[j],
        p.draw.link_inertia_scale[j], p.draw.friction_scale[j], p.draw.dead_time_scale[j],
        p.draw.noise_deg[j], p.draw.payload_kg, p.draw.payload_step ? " + step" : "",
        p.gravity_load[j], k_error.data());
  }
}

}  // namespace

/// The statistics table and item 4's targets over every arm, or only over the arms that can
/// hold their own gravity (`feasible_only`), with the arms that break each missed target.
void print_report(const std::vector<PlantResult>& plants, bool feasible_only) {
  std::array<std::array<Stats, kSpeedCount>, kLawCount> table{};
  for (std::size_t l = 0; l < kLawCount; ++l) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      table[l][s] = stats(plants, l, s, feasible_only);
    }
  }
  std::printf("\nRMS tracking error [deg] over t > 2 s      joint 1  joint 2  joint 3  joint 4\n");
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    std::printf("%s (T = %.0f s)\n", kSpeeds[s].name, kSpeeds[s].trajectory_period_s);
    for (std::size_t l = 0; l < kLawCount; ++l) {
      const Stats& st = table[l][s];
      for (const auto& [label, values] : {std::pair{"median", &st.median},
                                          std::pair{"p90", &st.p90}, std::pair{"max", &st.max}}) {
        std::printf("  %-9s %-7s", label == std::string("median") ? kLaws[l].name : "", label);
        std::printf("                    ");
        for (double v : *values) {
          std::printf(" %8.4f", v);
        }
        std::printf("\n");
      }
      std::printf("  %-9s diverged %d of %d runs\n", "", st.diverged, st.runs);
    }
  }

  // Item 4's targets.
  const std::size_t dr = law_index("mrac_dr");
  const std::size_t zn = law_index("pid_zn");
  const std::size_t tde = law_index("tde_ntsm");
  std::printf("\nTargets (docs/experiment.md)%s:\n", feasible_only ? ", feasible arms" : "");
  int dr_diverged = 0;
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    dr_diverged += table[dr][s].diverged;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double bound = std::min(table[zn][s].p90[j], table[tde][s].p90[j]);
      const bool met = table[dr][s].p90[j] <= bound;
      std::printf("  p90 %s joint %zu: mrac_dr %.4f <= min(pid_zn %.4f, tde_ntsm %.4f): %s\n",
                  kSpeeds[s].name, j + 1, table[dr][s].p90[j], table[zn][s].p90[j],
                  table[tde][s].p90[j], met ? "met" : "MISSED");
      if (!met) {
        print_breakers(plants, s, j, feasible_only);
      }
    }
  }
  std::printf("  diverged mrac_dr runs: %d (target 0): %s\n", dr_diverged,
              dr_diverged == 0 ? "met" : "MISSED");
  for (const PlantResult& p : plants) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const LawRun& r = p.runs[dr][s];
      if (r.ran && r.diverged && (p.feasible[s] || !feasible_only)) {
        std::printf("      arm %d %s: max |e| %s\n", p.index, kSpeeds[s].name,
                    json_array(r.max_abs_error_deg, 6).c_str());
      }
    }
  }
  for (std::size_t s = 0; s < kSpeedCount; ++s) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const bool met = table[dr][s].median[j] <= 0.5 * table[zn][s].median[j];
      std::printf("  median %s joint %zu: mrac_dr %.4f <= half of pid_zn %.4f: %s\n",
                  kSpeeds[s].name, j + 1, table[dr][s].median[j], table[zn][s].median[j],
                  met ? "met" : "MISSED");
    }
  }
}

/// Diverged arms (at either speed) per law, split by the arm's largest payload (start + step):
/// the payload is what most often breaks an arm this light.
void print_by_payload(const std::vector<PlantResult>& plants) {
  constexpr double kSplitKg = 0.4;
  std::printf("\nDiverged arms (either speed) by the largest payload, below / from %.1f kg:\n",
              kSplitKg);
  for (std::size_t l = 0; l < kLawCount; ++l) {
    std::array<int, 2> diverged{};
    std::array<int, 2> ran{};
    for (const PlantResult& p : plants) {
      const double payload_kg = p.draw.payload_kg + (p.draw.payload_step ? 0.5 : 0.0);
      const std::size_t heavy = payload_kg >= kSplitKg ? 1 : 0;
      const LawRun& slow = p.runs[l][0];
      const LawRun& fast = p.runs[l][1];
      ran[heavy] += slow.ran || fast.ran ? 1 : 0;
      diverged[heavy] += slow.diverged || fast.diverged ? 1 : 0;
    }
    std::printf("  %-9s %3d of %3d   /   %3d of %3d\n", kLaws[l].name, diverged[0], ran[0],
                diverged[1], ran[1]);
  }
}

void print_onsets(const std::vector<PlantResult>& plants) {
  std::printf(
      "\nDiverged runs by what happened first on the joint that diverged first (oscillation: "
      "e grew at the frequency given before any saturation; saturation: |u| at the limit for "
      ">= 0.1 s first; drift: neither):\n");
  for (std::size_t l = 0; l < kLawCount; ++l) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      std::array<int, 4> count{};
      std::vector<double> hz;
      std::array<int, kJointCount> by_joint{};
      for (const PlantResult& p : plants) {
        const LawRun& r = p.runs[l][s];
        if (!r.ran || r.first_joint < 0) {
          continue;
        }
        const DivergenceOnset& o = r.onset[static_cast<std::size_t>(r.first_joint)];
        ++count[static_cast<std::size_t>(o.cause)];
        ++by_joint[static_cast<std::size_t>(r.first_joint)];
        if (o.cause == OnsetCause::kOscillation) {
          hz.push_back(o.oscillation_hz);
        }
      }
      std::sort(hz.begin(), hz.end());
      std::printf(
          "  %-9s %s: oscillation %2d (%.1f-%.1f Hz, median %.1f), saturation %2d, drift %2d; "
          "first joint 1-4: %d %d %d %d\n",
          kLaws[l].name, kSpeeds[s].name, count[1], hz.empty() ? NAN : hz.front(),
          hz.empty() ? NAN : hz.back(), hz.empty() ? NAN : hz[hz.size() / 2], count[2], count[3],
          by_joint[0], by_joint[1], by_joint[2], by_joint[3]);
    }
  }
  const std::size_t dr = law_index("mrac_dr");
  const std::size_t pid = law_index("pid");
  std::printf(
      "  each diverged mrac_dr run (first joint: cause, |e| > 10 deg at t, time at the limit "
      "before, e's frequency and growth before the first event; pid on the same arm):\n");
  for (const PlantResult& p : plants) {
    for (std::size_t s = 0; s < kSpeedCount; ++s) {
      const LawRun& r = p.runs[dr][s];
      if (!r.ran || r.first_joint < 0) {
        continue;
      }
      const DivergenceOnset& o = r.onset[static_cast<std::size_t>(r.first_joint)];
      const LawRun& other = p.runs[pid][s];
      std::printf(
          "    arm %2d %s payload %.2f%s kg%s: joint %d %-11s t %5.2f s, %4.2f s at limit, %4.1f "
          "Hz x%.1f | pid %s\n",
          p.index, kSpeeds[s].name, p.draw.payload_kg, p.draw.payload_step ? "+.5" : "   ",
          p.feasible[s] ? "" : " (infeasible)", r.first_joint + 1, onset_cause_name(o.cause),
          o.diverged_at_s, o.saturated_s, o.oscillation_hz, o.oscillation_growth,
          other.diverged ? "diverged" : "held");
    }
  }
}

void print_diagnosis(const std::vector<PlantResult>& plants) {
  std::printf(
      "\ndiagnosis, slow: per arm the payload (+step), commissioned K / true K - 1 [%%], and "
      "mrac_dr's max |e| [deg] per joint from the arm's model, with gamma = 0, and from the "
      "linearised true model (diagnostic only); pid_zn's max |e|\n");
  const auto row = [](const LawRun& r) {
    std::array<char, 64> text{};
    if (!r.ran) {
      return std::string("        (not run)          ");
    }
    std::snprintf(text.data(), text.size(), "%5.2g %5.2g %5.2g %5.2g%s", r.max_abs_error_deg[0],
                  r.max_abs_error_deg[1], r.max_abs_error_deg[2], r.max_abs_error_deg[3],
                  r.diverged ? " D" : "  ");
    return std::string(text.data());
  };
  for (const PlantResult& p : plants) {
    std::array<char, 96> head{};
    std::snprintf(head.data(), head.size(), "  arm %2d %.2f%s kg K err", p.index, p.draw.payload_kg,
                  p.draw.payload_step ? "+.5" : "   ");
    std::string line = head.data();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      std::array<char, 16> k{};
      std::snprintf(k.data(), k.size(), " %+5.0f",
                    p.commissioned ? 100.0 * (p.gain[j] / p.true_gain[j] - 1.0) : std::nan(""));
      line += k.data();
    }
    std::printf("%s | model %s | g0 %s | true %s | zn %s\n", line.c_str(),
                row(p.runs[0][0]).c_str(), row(p.frozen_runs[0]).c_str(),
                row(p.oracle_runs[0]).c_str(), row(p.runs[1][0]).c_str());
    std::printf("         gravity load %s\n", json_array(p.gravity_load, 6).c_str());
    for (const auto& [name, r] :
         {std::pair{"model", &p.runs[0][0]}, {"true ", &p.oracle_runs[0]}}) {
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (r->ran && std::isfinite(r->diverged_at_s[j])) {
          std::printf(
              "         %s joint %zu: |e| > 10 deg at t = %.2f s, max |u| %.2f V, max |d| "
              "%.2f V before\n",
              name, j + 1, r->diverged_at_s[j], r->max_u_before_v[j], r->max_d_before_v[j]);
        }
      }
    }
  }
}

}  // namespace mrac::experiment
