#include "montecarlo_onset.hpp"

#include <algorithm>
#include <cmath>

namespace mrac::experiment {
namespace {

constexpr double kSustainedS = 0.1;  // saturation this long is an event
constexpr double kWindowS = 2.0;     // e is read over this long before the event
constexpr int kMinCrossings = 4;     // two periods
constexpr double kMinGrowth = 1.3;
constexpr double kMinOscillationDeg = 0.02;  // above the sensor noise

struct Oscillation {
  double hz = std::nan("");
  double growth = std::nan("");
  double rms_deg = std::nan("");
  int crossings = 0;
};

// e over cycles [first, last), its linear trend removed; zero crossings with a hysteresis of
// 10% of the largest |detrended e|.
Oscillation read_oscillation(const std::vector<CycleRecord>& cycles, std::size_t joint,
                             std::size_t first, std::size_t last) {
  Oscillation out;
  const std::size_t n = last - first;
  if (n < 8) {
    return out;
  }
  double st = 0.0, se = 0.0, stt = 0.0, ste = 0.0;
  for (std::size_t i = first; i < last; ++i) {
    const double t = cycles[i].t_s;
    const double e = cycles[i].e_deg[joint];
    st += t;
    se += e;
    stt += t * t;
    ste += t * e;
  }
  const double count = static_cast<double>(n);
  const double denominator = count * stt - st * st;
  const double slope = denominator != 0.0 ? (count * ste - st * se) / denominator : 0.0;
  const double offset = (se - slope * st) / count;
  std::vector<double> detrended(n);
  double largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    detrended[i] = cycles[first + i].e_deg[joint] - (offset + slope * cycles[first + i].t_s);
    largest = std::max(largest, std::abs(detrended[i]));
  }
  const double hysteresis = 0.1 * largest;
  int side = 0;
  for (double value : detrended) {
    const int now = value > hysteresis ? 1 : (value < -hysteresis ? -1 : side);
    if (side != 0 && now != side) {
      ++out.crossings;
    }
    side = now;
  }
  const double span_s = cycles[last - 1].t_s - cycles[first].t_s;
  out.hz = span_s > 0.0 ? out.crossings / (2.0 * span_s) : std::nan("");
  double early = 0.0, late = 0.0;
  const std::size_t half = n / 2;
  for (std::size_t i = 0; i < n; ++i) {
    (i < half ? early : late) += detrended[i] * detrended[i];
  }
  early = std::sqrt(early / static_cast<double>(half));
  late = std::sqrt(late / static_cast<double>(n - half));
  out.rms_deg = late;
  out.growth = early > 0.0 ? late / early : INFINITY;
  return out;
}

}  // namespace

const char* onset_cause_name(OnsetCause cause) noexcept {
  switch (cause) {
    case OnsetCause::kNone:
      return "none";
    case OnsetCause::kOscillation:
      return "oscillation";
    case OnsetCause::kSaturation:
      return "saturation";
    case OnsetCause::kDrift:
      return "drift";
  }
  return "?";
}

DivergenceOnset divergence_onset(const std::vector<CycleRecord>& cycles, std::size_t joint,
                                 double error_limit_deg, double voltage_limit_v) {
  DivergenceOnset out;
  out.diverged_at_s = std::nan("");
  out.saturated_at_s = std::nan("");
  out.oscillation_hz = std::nan("");
  out.oscillation_growth = std::nan("");
  out.oscillation_deg = std::nan("");
  const double period_s = cycles.size() > 1 ? cycles[1].t_s - cycles[0].t_s : 0.01;
  std::size_t diverged = cycles.size();
  std::size_t saturated = cycles.size();
  std::size_t run_start = 0;
  bool in_run = false;
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const bool at_limit = std::abs(cycles[i].u_v[joint]) >= voltage_limit_v - 1e-3;
    if (at_limit) {
      out.saturated_s += period_s;
      if (!in_run) {
        run_start = i;
        in_run = true;
      }
      if (saturated == cycles.size() &&
          cycles[i].t_s - cycles[run_start].t_s >= kSustainedS - 1e-9) {
        saturated = run_start;
      }
    } else {
      in_run = false;
    }
    if (!(std::abs(cycles[i].e_deg[joint]) <= error_limit_deg)) {
      diverged = i;
      break;
    }
  }
  if (diverged == cycles.size()) {
    out.saturated_s = 0.0;
    return out;
  }
  out.diverged_at_s = cycles[diverged].t_s;
  if (saturated < diverged) {
    out.saturated_at_s = cycles[saturated].t_s;
  }
  const std::size_t event = std::min(saturated, diverged);
  const auto window = static_cast<std::size_t>(std::lround(kWindowS / period_s));
  const std::size_t first = event > window ? event - window : 0;
  const Oscillation oscillation = read_oscillation(cycles, joint, first, event);
  out.oscillation_hz = oscillation.hz;
  out.oscillation_growth = oscillation.growth;
  out.oscillation_deg = oscillation.rms_deg;
  if (oscillation.crossings >= kMinCrossings && oscillation.growth > kMinGrowth &&
      oscillation.rms_deg > kMinOscillationDeg) {
    out.cause = OnsetCause::kOscillation;
  } else if (saturated < diverged) {
    out.cause = OnsetCause::kSaturation;
  } else {
    out.cause = OnsetCause::kDrift;
  }
  return out;
}

}  // namespace mrac::experiment
