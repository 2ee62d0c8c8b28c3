#include "mrac/ident/joint_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

namespace mrac::ident {
namespace {

// Regressors of the second difference y[n] = θ[n+1] − 2θ[n] + θ[n−1]:
// [θ̃[n], Δθ[n], u_τ[n], u_τ[n−1], 1, sgn[n], sgn[n−1]].
constexpr int kRegressors = 7;
using Vector = Eigen::Matrix<double, kRegressors, 1>;
using Matrix = Eigen::Matrix<double, kRegressors, kRegressors>;
constexpr std::size_t kMinSamples = 50;

struct Fit {
  Vector p = Vector::Zero();
  Matrix information = Matrix::Zero();  // ΦᵀΦ
  double rss = std::numeric_limits<double>::infinity();
  std::size_t samples = 0;
  bool ok = false;
};

/// The command the joint acts on over [nT, (n+1)T) with dead time τ = mT + δ: the mean of the
/// delayed zero-order-hold input over the interval.
double delayed_input_v(std::span<const double> u, std::ptrdiff_t n, std::ptrdiff_t m,
                       double fraction) noexcept {
  const auto at = [&](std::ptrdiff_t k) { return k >= 0 ? u[static_cast<std::size_t>(k)] : 0.0; };
  return (1.0 - fraction) * at(n - m) + fraction * at(n - m - 1);
}

Fit fit_at_delay(std::span<const double> theta, std::span<const double> u, double delay_s,
                 const EstimatorParams& params) {
  const double period_s = params.period_s;
  const auto m = static_cast<std::ptrdiff_t>(std::floor(delay_s / period_s + 1e-9));
  const double fraction = delay_s / period_s - static_cast<double>(m);
  const double deadband_deg = params.sign_deadband_deg_s * period_s;
  const auto sign_of_step = [&](std::ptrdiff_t n) {
    const double step = theta[static_cast<std::size_t>(n)] - theta[static_cast<std::size_t>(n - 1)];
    return std::abs(step) < deadband_deg ? 0.0 : (step > 0.0 ? 1.0 : -1.0);
  };
  const double start_deg = theta.front();
  Fit fit;
  Vector g = Vector::Zero();
  double yy = 0.0;
  const auto count = static_cast<std::ptrdiff_t>(theta.size());
  for (std::ptrdiff_t n = m + 2; n + 1 < count; ++n) {
    const auto i = static_cast<std::size_t>(n);
    Vector phi;
    phi << theta[i] - start_deg, theta[i] - theta[i - 1], delayed_input_v(u, n, m, fraction),
        delayed_input_v(u, n - 1, m, fraction), 1.0, sign_of_step(n), sign_of_step(n - 1);
    const double y = theta[i + 1] - 2.0 * theta[i] + theta[i - 1];
    fit.information.noalias() += phi * phi.transpose();
    g.noalias() += phi * y;
    yy += y * y;
    ++fit.samples;
  }
  if (fit.samples < kMinSamples) {
    return fit;
  }
  // A small ridge keeps an unexcited column (e.g. no Coulomb sign ever) from making it singular.
  Matrix regularised = fit.information;
  regularised.diagonal().array() += 1e-12 * (1.0 + fit.information.diagonal().maxCoeff());
  const Eigen::LDLT<Matrix> ldlt(regularised);
  if (ldlt.info() != Eigen::Success) {
    return fit;
  }
  fit.p = ldlt.solve(g);
  fit.rss = std::max(0.0, yy - fit.p.dot(g));
  fit.ok = fit.p.allFinite();
  return fit;
}

struct Physical {
  double gain = 0.0, damping = 0.0, stiffness = 0.0, offset = 0.0, coulomb = 0.0;
  bool ok = false;
};
using Derived = Eigen::Matrix<double, 5, 1>;

/// The continuous parameters of a discrete fit: poles z of z² − α1·z − α2, s = ln(z)/T,
/// a = −(s1 + s2), g_s = −s1·s2, K = Σβ / (h(s1)·h(s2)) with h(s) = (e^{sT} − 1)/s.
Physical to_physical(const Vector& p, double period_s) {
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
  const auto h = [&](C z, C s) { return std::abs(s) * period_s < 1e-9 ? C(period_s) : (z - 1.0) / s; };
  const double beta = p(2) + p(3);
  Physical out;
  out.damping = -(s1 + s2).real();
  out.stiffness = -(s1 * s2).real();
  out.gain = (C(beta) / (h(z1, s1) * h(z2, s2))).real();
  out.offset = p(4) / beta;
  out.coulomb = -(p(5) + p(6)) / beta;
  out.ok = std::isfinite(out.gain) && std::isfinite(out.damping) && beta != 0.0;
  return out;
}

Derived as_vector(const Physical& x) {
  Derived v;
  v << x.gain, x.damping, x.stiffness, x.offset, x.coulomb;
  return v;
}

}  // namespace

Result<void> validate(const EstimatorParams& p) {
  if (!(std::isfinite(p.period_s) && p.period_s > 0.0)) {
    return fail("period_s: " + std::to_string(p.period_s) + " must be finite and > 0");
  }
  if (!(std::isfinite(p.max_dead_time_s) && p.max_dead_time_s >= 0.0 && p.max_dead_time_s <= 1.0)) {
    return fail("max_dead_time_s: " + std::to_string(p.max_dead_time_s) + " must be in [0, 1]");
  }
  if (!(std::isfinite(p.dead_time_step_s) && p.dead_time_step_s > 0.0)) {
    return fail("dead_time_step_s: " + std::to_string(p.dead_time_step_s) + " must be > 0");
  }
  if (!(std::isfinite(p.sign_deadband_deg_s) && p.sign_deadband_deg_s >= 0.0)) {
    return fail("sign_deadband_deg_s: " + std::to_string(p.sign_deadband_deg_s) +
                " must be finite and >= 0");
  }
  return {};
}

Result<JointModelEstimate> estimate_joint_model(std::span<const double> position_deg,
                                                std::span<const double> voltage_v,
                                                const EstimatorParams& params) {
  if (auto ok = validate(params); !ok) {
    return std::unexpected(ok.error());
  }
  if (position_deg.size() != voltage_v.size()) {
    return fail("positions and commands differ in length");
  }
  const auto steps = static_cast<int>(std::floor(params.max_dead_time_s / params.dead_time_step_s));
  std::vector<double> rss(static_cast<std::size_t>(steps) + 1,
                          std::numeric_limits<double>::infinity());
  Fit best;
  int best_index = -1;
  for (int k = 0; k <= steps; ++k) {
    const Fit fit = fit_at_delay(position_deg, voltage_v, k * params.dead_time_step_s, params);
    if (!fit.ok) {
      continue;
    }
    rss[static_cast<std::size_t>(k)] = fit.rss;
    if (fit.rss < best.rss && to_physical(fit.p, params.period_s).ok) {
      best = fit;
      best_index = k;
    }
  }
  if (best_index < 0) {
    return fail("no fit: " + std::to_string(position_deg.size()) +
                " samples, too few, unexcited or without a second-order model");
  }
  const Physical x = to_physical(best.p, params.period_s);
  const double dof = static_cast<double>(best.samples) - kRegressors;
  const double variance = best.rss / dof;
  const Matrix covariance = variance * best.information.inverse();

  // Delta method: the Jacobian of the physical parameters by central differences.
  Eigen::Matrix<double, 5, kRegressors> jacobian;
  for (int i = 0; i < kRegressors; ++i) {
    const double h = 1e-6 * std::max(std::abs(best.p(i)), std::sqrt(covariance(i, i)) + 1e-12);
    Vector up = best.p, down = best.p;
    up(i) += h;
    down(i) -= h;
    jacobian.col(i) = (as_vector(to_physical(up, params.period_s)) -
                       as_vector(to_physical(down, params.period_s))) / (2.0 * h);
  }
  const Eigen::Matrix<double, 5, 5> derived = jacobian * covariance * jacobian.transpose();
  const auto se = [&](int i) { return std::sqrt(std::max(0.0, derived(i, i))); };

  // τ: RSS(τ) ≈ RSS* + ½·RSS''·(τ − τ*)² gives var(τ) = 2σ²/RSS''.
  double dead_time_se_s = params.max_dead_time_s;
  const auto k = static_cast<std::size_t>(best_index);
  if (best_index > 0 && best_index < steps && std::isfinite(rss[k - 1]) &&
      std::isfinite(rss[k + 1])) {
    const double curvature = (rss[k + 1] - 2.0 * rss[k] + rss[k - 1]) /
                             (params.dead_time_step_s * params.dead_time_step_s);
    if (curvature > 0.0) {
      dead_time_se_s = std::sqrt(2.0 * variance / curvature);
    }
  }
  JointModelEstimate out;
  out.gain_deg_s2_per_v = {x.gain, se(0)};
  out.damping_per_s = {x.damping, se(1)};
  out.gravity_stiffness_per_s2 = {x.stiffness, se(2)};
  out.gravity_offset_v = {x.offset, se(3)};
  out.coulomb_v = {x.coulomb, se(4)};
  out.dead_time_s = {best_index * params.dead_time_step_s, dead_time_se_s};
  out.residual_rms_deg = std::sqrt(best.rss / static_cast<double>(best.samples));
  out.samples = best.samples;
  return out;
}

}  // namespace mrac::ident
