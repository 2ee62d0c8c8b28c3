#include "mrac/ident/joint_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "arx_fit.hpp"

namespace mrac::ident {
namespace {

using detail::Fit;
using detail::kRegressors;
using detail::Matrix;
using detail::Vector;

struct Physical {
  double gain = 0.0, damping = 0.0, stiffness = 0.0, offset = 0.0, coulomb = 0.0;
  bool ok = false;
};
using Derived = Eigen::Matrix<double, 5, 1>;

/// The continuous parameters of a discrete fit: poles z of z² − α1·z − α2, s = ln(z)/T,
/// a = −(s1 + s2), g_s = −s1·s2, K = Σβ / ((1 − z_d)·h(s1)·h(s2)) with h(s) = (e^{sT} − 1)/s
/// and z_d the divided-out drive lag's pole (0 without one: Σβ over β0..β2 then).
Physical to_physical(const Vector& p, double period_s, double lag_pole) {
  using C = std::complex<double>;
  const double alpha2 = -p(1) - 1.0;
  const double alpha1 = p(0) + 2.0 + p(1);
  const C root = std::sqrt(C(alpha1 * alpha1 + 4.0 * alpha2, 0.0));
  const C z1 = (alpha1 + root) / 2.0;
  const C z2 = (alpha1 - root) / 2.0;
  if ((z1.imag() == 0.0 && z1.real() <= 0.0) || (z2.imag() == 0.0 && z2.real() <= 0.0)) {
    return {};  // a negative real discrete pole: no continuous second-order model
  }
  const C s1 = std::log(z1) / period_s;
  const C s2 = std::log(z2) / period_s;
  const auto h = [&](C z, C s) {
    return std::abs(s) * period_s < 1e-9 ? C(period_s) : (z - 1.0) / s;
  };
  const double beta = (p(2) + p(3) + p(4) + (lag_pole > 0.0 ? p(5) : 0.0)) / (1.0 - lag_pole);
  Physical out;
  out.damping = -(s1 + s2).real();
  out.stiffness = -(s1 * s2).real();
  out.gain = (C(beta) / (h(z1, s1) * h(z2, s2))).real();
  out.offset = p(detail::kConstant) / beta;
  out.coulomb = -(p(detail::kSign) + p(detail::kSign + 1)) / beta;
  // A joint that the command accelerates forwards and its motion damps: K > 0, a > 0.
  out.ok = std::isfinite(out.gain) && std::isfinite(out.damping) && beta != 0.0 && out.gain > 0.0 &&
           out.damping > 0.0;
  return out;
}

Derived as_vector(const Physical& x) {
  Derived v;
  v << x.gain, x.damping, x.stiffness, x.offset, x.coulomb;
  return v;
}

/// The input coefficients β / Σβ of the exact discretisation of θ̈ = −a·θ̇ + g_s·θ + K·v,
/// T_d·v̇ = u − v (no lag: v = u), when u is delayed by δ in [0, T): the response y to a unit
/// pulse over [δ, T + δ), integrated with RK4, filtered like the fit's positions
/// (y'_k = y_k − z_d·y_{k−1}), gives β0 = y'1, β1 = y'2 − α1·y'1, β2 = y'3 − α1·y'2 − α2·y'1,
/// β3 = y'4 − α1·y'3 − α2·y'2 (0 without a lag). Returns the first `inputs` of them.
Eigen::VectorXd pulse_pattern(const Physical& x, double alpha1, double alpha2, double delta_s,
                              double period_s, double lag_s, int inputs) {
  constexpr int kSubsteps = 200;
  const double h = period_s / kSubsteps;
  const double lag_pole = lag_s > 0.0 ? std::exp(-period_s / lag_s) : 0.0;
  // State: position, velocity, drive voltage (the lag's output; u itself without a lag).
  Eigen::Vector3d state = Eigen::Vector3d::Zero();
  std::array<double, 5> samples{};
  for (int k = 0; k < 4 * kSubsteps; ++k) {
    const double t = k * h;
    const double u = (t + 0.5 * h >= delta_s && t + 0.5 * h < delta_s + period_s) ? 1.0 : 0.0;
    const auto derivative = [&](const Eigen::Vector3d& s) {
      const double drive = lag_s > 0.0 ? s(2) : u;
      return Eigen::Vector3d(s(1), -x.damping * s(1) + x.stiffness * s(0) + drive,
                             lag_s > 0.0 ? (u - s(2)) / lag_s : 0.0);
    };
    const Eigen::Vector3d k1 = derivative(state);
    const Eigen::Vector3d k2 = derivative(state + 0.5 * h * k1);
    const Eigen::Vector3d k3 = derivative(state + 0.5 * h * k2);
    const Eigen::Vector3d k4 = derivative(state + h * k3);
    state += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if ((k + 1) % kSubsteps == 0) {
      samples[static_cast<std::size_t>((k + 1) / kSubsteps)] = state(0);
    }
  }
  std::array<double, 5> y{};
  for (std::size_t k = 1; k < y.size(); ++k) {
    y[k] = samples[k] - lag_pole * samples[k - 1];
  }
  Eigen::Vector4d beta(y[1], y[2] - alpha1 * y[1], y[3] - alpha1 * y[2] - alpha2 * y[1],
                       y[4] - alpha1 * y[3] - alpha2 * y[2]);
  const Eigen::VectorXd used = beta.head(inputs);
  return used / used.sum();
}

struct DeadTime {
  double fraction_s = 0.0;
  double standard_error_s = 0.0;
};

/// δ in [0, T) whose pulse pattern is closest to the fitted β / Σβ; its standard error from the
/// pattern's slope and the β's covariance.
DeadTime fractional_delay(const Vector& p, const Matrix& covariance, const Physical& x,
                          double period_s, double lag_s) {
  const int inputs = lag_s > 0.0 ? detail::kInputs : detail::kInputs - 1;
  const double alpha2 = -p(1) - 1.0;
  const double alpha1 = p(0) + 2.0 + p(1);
  const Eigen::VectorXd beta = p.segment(2, inputs);
  const Eigen::VectorXd ratio = beta / beta.sum();
  // d ratio / d beta, for the ratio's covariance.
  const Eigen::MatrixXd jacobian =
      (Eigen::MatrixXd::Identity(inputs, inputs) - ratio * Eigen::RowVectorXd::Ones(inputs)) /
      beta.sum();
  const Eigen::MatrixXd ratio_covariance =
      jacobian * covariance.block(2, 2, inputs, inputs) * jacobian.transpose();
  const auto pattern = [&](double delta_s) {
    return pulse_pattern(x, alpha1, alpha2, delta_s, period_s, lag_s, inputs);
  };
  constexpr int kGrid = 40;
  DeadTime best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kGrid; ++k) {
    const double delta_s = period_s * k / kGrid;
    const double distance = (pattern(delta_s) - ratio).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best.fraction_s = delta_s;
    }
  }
  const double step_s = period_s / kGrid;
  const Eigen::VectorXd slope =
      (pattern(best.fraction_s + step_s) - pattern(std::max(0.0, best.fraction_s - step_s))) /
      (best.fraction_s >= step_s ? 2.0 * step_s : step_s);
  const double slope_norm2 = slope.squaredNorm();
  best.standard_error_s =
      slope_norm2 > 0.0 ? std::sqrt(std::abs(slope.dot(ratio_covariance * slope))) / slope_norm2
                        : period_s;
  return best;
}

/// The covariance of the discrete parameters: the Gauss–Newton covariance of the multi-step
/// criterion at its minimum (or of the one-step two-stage least squares).
Matrix parameter_covariance(const Fit& best, const EstimatorParams& params) {
  const double dof = static_cast<double>(best.samples) - kRegressors;
  if (params.prediction_horizon > 1) {
    const Eigen::VectorXd errors = detail::prediction_errors(
        best.p, best, best.theta, params.prediction_horizon, params.estimate_initial_positions);
    Eigen::MatrixXd jacobian(errors.size(), kRegressors);
    for (int i = 0; i < kRegressors; ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(best.p(i)));
      Vector shifted = best.p;
      shifted(i) += h;
      jacobian.col(i) =
          (errors - detail::prediction_errors(shifted, best, best.theta, params.prediction_horizon,
                                              params.estimate_initial_positions)) /
          h;
    }
    Matrix normal = jacobian.transpose() * jacobian;
    normal.diagonal().array() += 1e-12 * (1.0 + normal.diagonal().maxCoeff());
    const auto windows = static_cast<double>(
        (best.regressors.rows() + params.prediction_horizon - 1) / params.prediction_horizon);
    const double shooting_dof = static_cast<double>(errors.size()) - kRegressors -
                                (params.estimate_initial_positions ? 2.0 * windows : 0.0);
    return (errors.squaredNorm() / shooting_dof) * normal.ldlt().solve(Matrix::Identity());
  }
  return (best.rss / dof) * best.information.ldlt().solve(Matrix::Identity());
}

/// Delta method: the covariance of (K, a, g_s, u_g, c) from that of the discrete parameters,
/// with the Jacobian by central differences.
Eigen::Matrix<double, 5, 5> physical_covariance(const Vector& p, const Matrix& covariance,
                                                const EstimatorParams& params) {
  const double lag_pole = detail::drive_lag_pole(params);
  Eigen::Matrix<double, 5, kRegressors> jacobian;
  for (int i = 0; i < kRegressors; ++i) {
    const double h = 1e-6 * std::max(std::abs(p(i)), std::sqrt(covariance(i, i)) + 1e-12);
    Vector up = p, down = p;
    up(i) += h;
    down(i) -= h;
    jacobian.col(i) = (as_vector(to_physical(up, params.period_s, lag_pole)) -
                       as_vector(to_physical(down, params.period_s, lag_pole))) /
                      (2.0 * h);
  }
  return jacobian * covariance * jacobian.transpose();
}

/// K and a of each of `segments` contiguous parts of the record, fitted at delay m as the
/// whole record was; segments without a physical fit are left out.
struct SegmentValues {
  std::vector<double> gain, damping;
};

SegmentValues fit_segments(std::span<const double> position_deg, std::span<const double> voltage_v,
                           std::span<const std::span<const double>> coupled_deg, std::ptrdiff_t m,
                           const EstimatorParams& params) {
  SegmentValues out;
  const double lag_pole = detail::drive_lag_pole(params);
  const auto count = static_cast<std::size_t>(params.stderr_segments);
  const std::size_t length = position_deg.size() / count;
  std::array<std::span<const double>, kMaxCoupledJoints> others;
  for (std::size_t s = 0; s < count; ++s) {
    const std::size_t first = s * length;
    for (std::size_t k = 0; k < coupled_deg.size(); ++k) {
      others[k] = coupled_deg[k].subspan(first, length);
    }
    const auto theta = position_deg.subspan(first, length);
    Fit fit = detail::fit_at_delay(theta, voltage_v.subspan(first, length),
                                   std::span(others.data(), coupled_deg.size()), m, params);
    if (!fit.ok) {
      continue;
    }
    if (params.prediction_horizon > 1) {
      const Vector refined = detail::refine_multi_step(fit, fit.theta, params.prediction_horizon,
                                                       params.estimate_initial_positions);
      if (to_physical(refined, params.period_s, lag_pole).ok) {
        fit.p = refined;
      }
    }
    const Physical x = to_physical(fit.p, params.period_s, lag_pole);
    if (x.ok) {
      out.gain.push_back(x.gain);
      out.damping.push_back(x.damping);
    }
  }
  return out;
}

std::string percent(double part, double whole) {
  return std::to_string(static_cast<int>(std::lround(100.0 * part / std::abs(whole)))) + "%";
}

}  // namespace

double batch_standard_error(std::span<const double> values) noexcept {
  if (values.size() < 2) {
    return 0.0;
  }
  double mean = 0.0;
  for (double v : values) {
    mean += v;
  }
  mean /= static_cast<double>(values.size());
  double squares = 0.0;
  for (double v : values) {
    squares += (v - mean) * (v - mean);
  }
  const auto n = static_cast<double>(values.size());
  return std::sqrt(squares / (n - 1.0) / n);
}

Result<void> validate(const EstimatorParams& p) {
  if (!(std::isfinite(p.period_s) && p.period_s > 0.0)) {
    return fail("period_s: " + std::to_string(p.period_s) + " must be finite and > 0");
  }
  if (!(std::isfinite(p.max_dead_time_s) && p.max_dead_time_s >= 0.0 && p.max_dead_time_s <= 1.0)) {
    return fail("max_dead_time_s: " + std::to_string(p.max_dead_time_s) + " must be in [0, 1]");
  }
  if (!(std::isfinite(p.sign_deadband_deg_s) && p.sign_deadband_deg_s >= 0.0)) {
    return fail("sign_deadband_deg_s: " + std::to_string(p.sign_deadband_deg_s) +
                " must be finite and >= 0");
  }
  if (!(std::isfinite(p.drive_lag_s) && p.drive_lag_s >= 0.0 && p.drive_lag_s <= 1.0)) {
    return fail("drive_lag_s: " + std::to_string(p.drive_lag_s) + " must be in [0, 1] s");
  }
  if (p.stderr_segments < 0 || p.stderr_segments > 20) {
    return fail("stderr_segments: " + std::to_string(p.stderr_segments) + " must be in [0, 20]");
  }
  if (!(std::isfinite(p.max_relative_stderr) && p.max_relative_stderr >= 0.0)) {
    return fail("max_relative_stderr: " + std::to_string(p.max_relative_stderr) +
                " must be finite and >= 0");
  }
  return {};
}

Result<JointModelEstimate> estimate_joint_model(
    std::span<const double> position_deg, std::span<const double> voltage_v,
    std::span<const std::span<const double>> coupled_deg, const EstimatorParams& params) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (position_deg.size() != voltage_v.size()) {
    return fail("positions and commands differ in length");
  }
  if (coupled_deg.size() > static_cast<std::size_t>(kMaxCoupledJoints)) {
    return fail("at most " + std::to_string(kMaxCoupledJoints) + " coupled joints, got " +
                std::to_string(coupled_deg.size()));
  }
  for (const auto& other : coupled_deg) {
    if (other.size() != position_deg.size()) {
      return fail("a coupled joint's record differs in length");
    }
  }
  const double lag_pole = detail::drive_lag_pole(params);
  const auto delays =
      static_cast<std::ptrdiff_t>(std::floor(params.max_dead_time_s / params.period_s + 1e-9));
  // Each whole-period delay m is fitted; the one with the smallest residual wins (the
  // multi-step prediction error when refining, else the one-step one).
  Fit best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::ptrdiff_t best_delay = -1;
  int singular = 0;
  for (std::ptrdiff_t m = 0; m <= delays; ++m) {
    Fit fit = detail::fit_at_delay(position_deg, voltage_v, coupled_deg, m, params);
    if (!fit.ok) {
      ++singular;
      continue;
    }
    if (params.prediction_horizon > 1) {
      // Refined even from an unphysical start: the multi-step criterion may still land on one.
      const Vector refined = detail::refine_multi_step(fit, fit.theta, params.prediction_horizon,
                                                       params.estimate_initial_positions);
      if (to_physical(refined, params.period_s, lag_pole).ok) {
        fit.p = refined;
      }
    }
    if (!to_physical(fit.p, params.period_s, lag_pole).ok) {
      continue;
    }
    const double cost =
        params.prediction_horizon > 1
            ? detail::prediction_errors(fit.p, fit, fit.theta, params.prediction_horizon,
                                        params.estimate_initial_positions)
                  .squaredNorm()
            : fit.rss;
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(fit);
      best_delay = m;
    }
  }
  if (best_delay < 0) {
    return fail(
        "no fit in " + std::to_string(position_deg.size()) + " samples: " +
        (singular == delays + 1
             ? std::string("too few or unexcited")
             : "at every dead time the fit has K <= 0, a <= 0 or poles no second-order "
               "joint has (too little excitation against the noise, or another structure)"));
  }
  const Physical x = to_physical(best.p, params.period_s, lag_pole);
  const Matrix covariance = parameter_covariance(best, params);
  const Eigen::Matrix<double, 5, 5> derived = physical_covariance(best.p, covariance, params);
  const auto se = [&](int i) { return std::sqrt(std::max(0.0, derived(i, i))); };
  const DeadTime fraction =
      fractional_delay(best.p, covariance, x, params.period_s, params.drive_lag_s);

  JointModelEstimate out;
  out.gain_deg_s2_per_v = {x.gain, se(0)};
  out.damping_per_s = {x.damping, se(1)};
  out.gravity_stiffness_per_s2 = {x.stiffness, se(2)};
  out.gravity_offset_v = {x.offset, se(3)};
  out.coulomb_v = {x.coulomb, se(4)};
  out.dead_time_s = {static_cast<double>(best_delay) * params.period_s + fraction.fraction_s,
                     fraction.standard_error_s};
  out.residual_rms_deg = std::sqrt(best.rss / static_cast<double>(best.samples));
  out.samples = best.samples;
  if (params.stderr_segments > 1) {
    const SegmentValues segments =
        fit_segments(position_deg, voltage_v, coupled_deg, best_delay, params);
    // Fewer than two physical segments: nothing to compare, so no confidence (100%).
    const bool compared = segments.gain.size() >= 2;
    out.gain_segment_stderr_deg_s2_per_v =
        compared ? batch_standard_error(segments.gain) : std::abs(x.gain);
    out.damping_segment_stderr_per_s =
        compared ? batch_standard_error(segments.damping) : std::abs(x.damping);
    out.gain_deg_s2_per_v.standard_error =
        std::max(out.gain_deg_s2_per_v.standard_error, out.gain_segment_stderr_deg_s2_per_v);
    out.damping_per_s.standard_error =
        std::max(out.damping_per_s.standard_error, out.damping_segment_stderr_per_s);
  }
  const double limit = params.max_relative_stderr;
  if (limit > 0.0 && (out.gain_deg_s2_per_v.standard_error > limit * x.gain ||
                      out.damping_per_s.standard_error > limit * x.damping)) {
    return fail("the fit is not reproducible: K = " + std::to_string(x.gain) + " ± " +
                percent(out.gain_deg_s2_per_v.standard_error, x.gain) +
                " deg/s²/V, a = " + std::to_string(x.damping) + " ± " +
                percent(out.damping_per_s.standard_error, x.damping) + " 1/s over " +
                std::to_string(params.stderr_segments) + " segments of the record (limit " +
                percent(limit, 1.0) +
                "): too little excitation against the noise, or a joint the rigid model does "
                "not describe (compliance, drive lag)");
  }
  return out;
}

}  // namespace mrac::ident
