#include "mrac/ident/joint_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace mrac::ident {
namespace {

// Regressors of the second difference y[n] = θ[n+1] − 2θ[n] + θ[n−1], for a dead time
// τ in [mT, (m+1)T): [θ̃[n], Δθ[n], u[n−m], u[n−m−1], u[n−m−2], 1, sgn[n], sgn[n−1], and the
// second differences of up to kMaxCoupled other joints]. Three input coefficients make the
// zero-order-hold discretisation exact for any τ in that range; the other joints' second
// differences carry the inertial coupling −(M_ik/M_ii)·θ̈_k.
constexpr int kOwnRegressors = 8;
constexpr int kRegressors = kOwnRegressors + kMaxCoupledJoints;
// Instruments (two-stage least squares): the regressors with θ taken two samples earlier, so
// that the position noise in y (at n+1, n, n−1) is not correlated with them; the other joints'
// noise is independent of this joint's, so their second differences are their own instruments.
constexpr int kInstruments = 11 + kMaxCoupledJoints;
using Vector = Eigen::Matrix<double, kRegressors, 1>;
using Matrix = Eigen::Matrix<double, kRegressors, kRegressors>;
using InstrumentVector = Eigen::Matrix<double, kInstruments, 1>;
using InstrumentMatrix = Eigen::Matrix<double, kInstruments, kInstruments>;
using CrossMatrix = Eigen::Matrix<double, kInstruments, kRegressors>;
constexpr std::size_t kMinSamples = 50;

constexpr std::ptrdiff_t kFirstRow = 4;  // the first n with every lag of the instruments

struct Fit {
  Vector p = Vector::Zero();
  Eigen::MatrixXd regressors;           // row r is n = kFirstRow + r
  Matrix information = Matrix::Zero();  // ΦᵀPzΦ
  double rss = std::numeric_limits<double>::infinity();
  std::size_t samples = 0;
  bool ok = false;
};

/// Zero-phase second-order Butterworth low-pass (forward, then backward) of every column.
void low_pass(Eigen::MatrixXd& columns, double band_hz, double period_s) {
  const double k = std::tan(std::numbers::pi * band_hz * period_s);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  const double b0 = k * k * norm, b1 = 2.0 * b0, b2 = b0;
  const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  const auto pass = [&](Eigen::Ref<Eigen::VectorXd> x, bool backward) {
    const Eigen::Index n = x.size();
    if (n == 0) {
      return;
    }
    const auto idx = [&](Eigen::Index i) { return backward ? n - 1 - i : i; };
    double x1 = x(idx(0)), x2 = x1, y1 = x1, y2 = x1;  // start at rest at the first value
    for (Eigen::Index i = 0; i < n; ++i) {
      const double x0 = x(idx(i));
      const double y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = x0;
      y2 = y1;
      y1 = y0;
      x(idx(i)) = y0;
    }
  };
  for (Eigen::Index c = 0; c < columns.cols(); ++c) {
    pass(columns.col(c), false);
    pass(columns.col(c), true);
  }
}

Fit fit_at_delay(std::span<const double> theta, std::span<const double> u,
                 std::span<const std::span<const double>> coupled, std::ptrdiff_t m,
                 const EstimatorParams& params) {
  const double deadband_deg = params.sign_deadband_deg_s * params.period_s;
  const auto at = [&](std::span<const double> x, std::ptrdiff_t k) {
    return x[static_cast<std::size_t>(k)];
  };
  const auto input = [&](std::ptrdiff_t k) { return k >= 0 ? at(u, k) : 0.0; };
  const auto sign_of_step = [&](std::ptrdiff_t n) {
    const double step = at(theta, n) - at(theta, n - 1);
    return std::abs(step) < deadband_deg ? 0.0 : (step > 0.0 ? 1.0 : -1.0);
  };
  const double start_deg = theta.front();
  Fit fit;
  const auto count = static_cast<std::ptrdiff_t>(theta.size());
  const std::ptrdiff_t first = kFirstRow;
  const std::ptrdiff_t rows = std::max<std::ptrdiff_t>(0, count - 1 - first);
  Eigen::MatrixXd regressors(rows, kRegressors);
  Eigen::MatrixXd instruments(rows, kInstruments);
  Eigen::VectorXd second_differences(rows);
  for (std::ptrdiff_t n = first; n + 1 < count; ++n) {
    Vector phi = Vector::Zero();
    phi.head<kOwnRegressors>() << at(theta, n) - start_deg, at(theta, n) - at(theta, n - 1),
        input(n - m), input(n - m - 1), input(n - m - 2), 1.0, sign_of_step(n), sign_of_step(n - 1);
    InstrumentVector z = InstrumentVector::Zero();
    z.head<11>() << at(theta, n - 2) - start_deg, at(theta, n - 2) - at(theta, n - 3),
        at(theta, n - 3) - at(theta, n - 4), input(n - m), input(n - m - 1), input(n - m - 2),
        input(n - m + 1), input(n - m - 3), 1.0, sign_of_step(n - 2), sign_of_step(n - 3);
    for (std::size_t k = 0; k < static_cast<std::size_t>(kMaxCoupledJoints); ++k) {
      const double second_difference =
          k < coupled.size()
              ? at(coupled[k], n + 1) - 2.0 * at(coupled[k], n) + at(coupled[k], n - 1)
              : 0.0;
      phi(kOwnRegressors + static_cast<int>(k)) = second_difference;
      z(11 + static_cast<int>(k)) = second_difference;
    }
    const std::ptrdiff_t row = n - first;
    regressors.row(row) = phi.transpose();
    if (params.instrumental) {
      instruments.row(row) = z.transpose();
    } else {  // Z = Φ: ordinary least squares
      instruments.row(row).setZero();
      instruments.row(row).head<kRegressors>() = phi.transpose();
    }
    second_differences(row) = at(theta, n + 1) - 2.0 * at(theta, n) + at(theta, n - 1);
  }
  if (params.band_hz > 0.0) {
    low_pass(regressors, params.band_hz, params.period_s);
    low_pass(instruments, params.band_hz, params.period_s);
    Eigen::MatrixXd y = second_differences;
    low_pass(y, params.band_hz, params.period_s);
    second_differences = y.col(0);
  }
  fit.samples = static_cast<std::size_t>(rows);
  if (fit.samples < kMinSamples) {
    return fit;
  }
  fit.regressors = regressors;
  const InstrumentMatrix zz = instruments.transpose() * instruments;
  const CrossMatrix zphi = instruments.transpose() * regressors;
  const InstrumentVector zy = instruments.transpose() * second_differences;
  const Matrix phiphi = regressors.transpose() * regressors;
  const Vector phiy = regressors.transpose() * second_differences;
  const double yy = second_differences.squaredNorm();
  // A small ridge keeps an unexcited column (e.g. no Coulomb sign ever) from making it singular.
  InstrumentMatrix zz_ridge = zz;
  zz_ridge.diagonal().array() += 1e-12 * (1.0 + zz.diagonal().maxCoeff());
  const Eigen::LDLT<InstrumentMatrix> zz_ldlt(zz_ridge);
  if (zz_ldlt.info() != Eigen::Success) {
    return fit;
  }
  const CrossMatrix projected = zz_ldlt.solve(zphi);  // (ZᵀZ)⁻¹ZᵀΦ
  fit.information = zphi.transpose() * projected;     // ΦᵀPzΦ
  Matrix information_ridge = fit.information;
  information_ridge.diagonal().array() += 1e-12 * (1.0 + fit.information.diagonal().maxCoeff());
  const Eigen::LDLT<Matrix> ldlt(information_ridge);
  if (ldlt.info() != Eigen::Success) {
    return fit;
  }
  fit.p = ldlt.solve(projected.transpose() * zy);
  fit.information = information_ridge;
  fit.rss = std::max(0.0, yy - 2.0 * fit.p.dot(phiy) + fit.p.dot(phiphi * fit.p));
  fit.ok = fit.p.allFinite();
  return fit;
}

/// The multi-step output error of the discrete model `p` (multiple shooting): in each window
/// of `horizon` steps θ̂ is simulated with the recorded inputs (commands, Coulomb signs, the
/// other joints' accelerations) from the two initial positions that fit the window best (a
/// 2×2 least-squares problem per window, since θ̂ is affine in them), and compared with the
/// measured θ. Estimating the initial positions, instead of taking the noisy measured ones,
/// keeps the position noise from biasing the fit; `estimate_initial` false takes the measured
/// ones (biased by the noise, but on the calibrated arm's compliant joints the better fit,
/// docs/commissioning.md).
Eigen::VectorXd prediction_errors(const Vector& p, const Fit& fit, std::span<const double> theta,
                                  std::ptrdiff_t horizon, bool estimate_initial) {
  const Eigen::Index rows = fit.regressors.rows();
  Eigen::VectorXd errors = Eigen::VectorXd::Zero(rows + 2 * ((rows + horizon - 1) / horizon));
  const double start_deg = theta.front();
  const Eigen::Matrix<double, kRegressors - 2, 1> exogenous_gains = p.tail<kRegressors - 2>();
  const auto step = [&](double previous, double current, double forced) {
    return 2.0 * current - previous + p(0) * current + p(1) * (current - previous) + forced;
  };
  Eigen::Index out = 0;
  std::vector<double> forced_path, free_a, free_b;
  for (Eigen::Index window = 0; window < rows; window += horizon) {
    const Eigen::Index end = std::min<Eigen::Index>(rows, window + horizon);
    const auto n0 = static_cast<std::size_t>(kFirstRow + window);
    // Samples n0−1 .. n0+len: the forced path from zero, and the two free paths.
    const auto len = static_cast<std::size_t>(end - window);
    forced_path.assign(len + 2, 0.0);
    free_a.assign(len + 2, 0.0);
    free_b.assign(len + 2, 0.0);
    free_a[0] = 1.0;  // θ[n0−1] = 1
    free_b[1] = 1.0;  // θ[n0] = 1
    for (std::size_t k = 0; k < len; ++k) {
      const auto r = static_cast<Eigen::Index>(window) + static_cast<Eigen::Index>(k);
      const double forced =
          fit.regressors.row(r).tail<kRegressors - 2>().dot(exogenous_gains) - p(0) * start_deg;
      forced_path[k + 2] = step(forced_path[k], forced_path[k + 1], forced);
      free_a[k + 2] = step(free_a[k], free_a[k + 1], 0.0);
      free_b[k + 2] = step(free_b[k], free_b[k + 1], 0.0);
    }
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < len + 2; ++k) {
      const Eigen::Vector2d basis(free_a[k], free_b[k]);
      const double target = theta[n0 - 1 + k] - forced_path[k];
      normal += basis * basis.transpose();
      rhs += basis * target;
    }
    const Eigen::Vector2d initial = estimate_initial ? Eigen::Vector2d(normal.ldlt().solve(rhs))
                                                     : Eigen::Vector2d(theta[n0 - 1], theta[n0]);
    for (std::size_t k = 0; k < len + 2; ++k) {
      errors(out++) =
          theta[n0 - 1 + k] - forced_path[k] - initial(0) * free_a[k] - initial(1) * free_b[k];
    }
  }
  return errors;
}

/// Levenberg–Marquardt on the multi-step prediction error, from `fit.p`: weights the band
/// where the rigid model holds more than the one-step (second-difference) equation does.
Vector refine_multi_step(const Fit& fit, std::span<const double> theta, std::ptrdiff_t horizon,
                         bool estimate_initial) {
  Vector p = fit.p;
  Eigen::VectorXd errors = prediction_errors(p, fit, theta, horizon, estimate_initial);
  double cost = errors.squaredNorm();
  double damping = 1e-3;
  Eigen::MatrixXd jacobian(errors.size(), kRegressors);
  for (int iteration = 0; iteration < 30; ++iteration) {
    for (int i = 0; i < kRegressors; ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(p(i)));
      Vector shifted = p;
      shifted(i) += h;
      jacobian.col(i) =
          (errors - prediction_errors(shifted, fit, theta, horizon, estimate_initial)) / h;
    }
    const Matrix normal = jacobian.transpose() * jacobian;
    const Vector gradient = jacobian.transpose() * errors;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Matrix damped = normal;
      damped.diagonal() += damping * (normal.diagonal().array() + 1e-12).matrix();
      const Vector candidate = p + damped.ldlt().solve(gradient);
      const Eigen::VectorXd candidate_errors =
          prediction_errors(candidate, fit, theta, horizon, estimate_initial);
      const double candidate_cost = candidate_errors.squaredNorm();
      if (std::isfinite(candidate_cost) && candidate_cost < cost) {
        improved = cost - candidate_cost > 1e-10 * cost;
        p = candidate;
        errors = candidate_errors;
        cost = candidate_cost;
        damping = std::max(1e-9, damping / 3.0);
        if (!improved) {
          return p;
        }
      } else {
        damping *= 4.0;
      }
    }
    if (!improved) {
      break;
    }
  }
  return p;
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
  const auto h = [&](C z, C s) {
    return std::abs(s) * period_s < 1e-9 ? C(period_s) : (z - 1.0) / s;
  };
  const double beta = p(2) + p(3) + p(4);
  Physical out;
  out.damping = -(s1 + s2).real();
  out.stiffness = -(s1 * s2).real();
  out.gain = (C(beta) / (h(z1, s1) * h(z2, s2))).real();
  out.offset = p(5) / beta;
  out.coulomb = -(p(6) + p(7)) / beta;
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

/// The input coefficients β0..β2 / Σβ of the exact discretisation of θ̈ = −a·θ̇ + g_s·θ + K·u
/// when u is delayed by δ in [0, T): the model's response to a unit pulse over [δ, T + δ),
/// integrated with RK4, gives β0 = y1, β1 = y2 − α1·y1, β2 = y3 − α1·y2 − α2·y1.
Eigen::Vector3d pulse_pattern(const Physical& x, double alpha1, double alpha2, double delta_s,
                              double period_s) {
  constexpr int kSubsteps = 200;
  const double h = period_s / kSubsteps;
  double position = 0.0, velocity = 0.0;
  std::array<double, 4> samples{};
  for (int k = 0; k < 3 * kSubsteps; ++k) {
    const double t = k * h;
    const double u = (t + 0.5 * h >= delta_s && t + 0.5 * h < delta_s + period_s) ? 1.0 : 0.0;
    const auto accel = [&](double q, double qd) { return -x.damping * qd + x.stiffness * q + u; };
    const double k1v = accel(position, velocity), k1x = velocity;
    const double k2v = accel(position + 0.5 * h * k1x, velocity + 0.5 * h * k1v);
    const double k2x = velocity + 0.5 * h * k1v;
    const double k3v = accel(position + 0.5 * h * k2x, velocity + 0.5 * h * k2v);
    const double k3x = velocity + 0.5 * h * k2v;
    const double k4v = accel(position + h * k3x, velocity + h * k3v);
    const double k4x = velocity + h * k3v;
    position += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    velocity += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if ((k + 1) % kSubsteps == 0) {
      samples[static_cast<std::size_t>((k + 1) / kSubsteps)] = position;
    }
  }
  const Eigen::Vector3d beta(samples[1], samples[2] - alpha1 * samples[1],
                             samples[3] - alpha1 * samples[2] - alpha2 * samples[1]);
  return beta / beta.sum();
}

struct DeadTime {
  double fraction_s = 0.0;
  double standard_error_s = 0.0;
};

/// δ in [0, T) whose pulse pattern is closest to the fitted β / Σβ; its standard error from the
/// pattern's slope and the β's covariance.
DeadTime fractional_delay(const Vector& p, const Matrix& covariance, const Physical& x,
                          double period_s) {
  const double alpha2 = -p(1) - 1.0;
  const double alpha1 = p(0) + 2.0 + p(1);
  const Eigen::Vector3d beta = p.segment<3>(2);
  const Eigen::Vector3d ratio = beta / beta.sum();
  // d ratio / d beta, for the ratio's covariance.
  const Eigen::Matrix3d jacobian =
      (Eigen::Matrix3d::Identity() - ratio * Eigen::RowVector3d::Ones()) / beta.sum();
  const Eigen::Matrix3d ratio_covariance =
      jacobian * covariance.block<3, 3>(2, 2) * jacobian.transpose();
  constexpr int kGrid = 40;
  DeadTime best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kGrid; ++k) {
    const double delta_s = period_s * k / kGrid;
    const double distance =
        (pulse_pattern(x, alpha1, alpha2, delta_s, period_s) - ratio).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best.fraction_s = delta_s;
    }
  }
  const double step_s = period_s / kGrid;
  const Eigen::Vector3d slope =
      (pulse_pattern(x, alpha1, alpha2, best.fraction_s + step_s, period_s) -
       pulse_pattern(x, alpha1, alpha2, std::max(0.0, best.fraction_s - step_s), period_s)) /
      (best.fraction_s >= step_s ? 2.0 * step_s : step_s);
  const double slope_norm2 = slope.squaredNorm();
  best.standard_error_s =
      slope_norm2 > 0.0 ? std::sqrt(std::abs(slope.dot(ratio_covariance * slope))) / slope_norm2
                        : period_s;
  return best;
}

}  // namespace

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
  const auto delays =
      static_cast<std::ptrdiff_t>(std::floor(params.max_dead_time_s / params.period_s + 1e-9));
  // Each whole-period delay m is fitted; the one with the smallest residual wins (the
  // multi-step prediction error when refining, else the one-step one).
  Fit best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::ptrdiff_t best_delay = -1;
  for (std::ptrdiff_t m = 0; m <= delays; ++m) {
    Fit fit = fit_at_delay(position_deg, voltage_v, coupled_deg, m, params);
    if (!fit.ok || !to_physical(fit.p, params.period_s).ok) {
      continue;
    }
    double cost = fit.rss;
    if (params.prediction_horizon > 1) {
      const Vector refined = refine_multi_step(fit, position_deg, params.prediction_horizon,
                                               params.estimate_initial_positions);
      if (to_physical(refined, params.period_s).ok) {
        fit.p = refined;
      }
      cost = prediction_errors(fit.p, fit, position_deg, params.prediction_horizon,
                               params.estimate_initial_positions)
                 .squaredNorm();
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(fit);
      best_delay = m;
    }
  }
  if (best_delay < 0) {
    return fail("no fit: " + std::to_string(position_deg.size()) +
                " samples, too few, unexcited or without a second-order model");
  }
  const Physical x = to_physical(best.p, params.period_s);
  const double dof = static_cast<double>(best.samples) - kRegressors;
  Matrix covariance;
  if (params.prediction_horizon > 1) {
    // Gauss–Newton covariance of the multi-step criterion at its minimum.
    const Eigen::VectorXd errors = prediction_errors(
        best.p, best, position_deg, params.prediction_horizon, params.estimate_initial_positions);
    Eigen::MatrixXd jacobian(errors.size(), kRegressors);
    for (int i = 0; i < kRegressors; ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(best.p(i)));
      Vector shifted = best.p;
      shifted(i) += h;
      jacobian.col(i) =
          (errors - prediction_errors(shifted, best, position_deg, params.prediction_horizon,
                                      params.estimate_initial_positions)) /
          h;
    }
    Matrix normal = jacobian.transpose() * jacobian;
    normal.diagonal().array() += 1e-12 * (1.0 + normal.diagonal().maxCoeff());
    const auto windows = static_cast<double>(
        (best.regressors.rows() + params.prediction_horizon - 1) / params.prediction_horizon);
    const double shooting_dof = static_cast<double>(errors.size()) - kRegressors -
                                (params.estimate_initial_positions ? 2.0 * windows : 0.0);
    covariance = (errors.squaredNorm() / shooting_dof) * normal.ldlt().solve(Matrix::Identity());
  } else {
    covariance = (best.rss / dof) * best.information.ldlt().solve(Matrix::Identity());
  }

  // Delta method: the Jacobian of the physical parameters by central differences.
  Eigen::Matrix<double, 5, kRegressors> jacobian;
  for (int i = 0; i < kRegressors; ++i) {
    const double h = 1e-6 * std::max(std::abs(best.p(i)), std::sqrt(covariance(i, i)) + 1e-12);
    Vector up = best.p, down = best.p;
    up(i) += h;
    down(i) -= h;
    jacobian.col(i) = (as_vector(to_physical(up, params.period_s)) -
                       as_vector(to_physical(down, params.period_s))) /
                      (2.0 * h);
  }
  const Eigen::Matrix<double, 5, 5> derived = jacobian * covariance * jacobian.transpose();
  const auto se = [&](int i) { return std::sqrt(std::max(0.0, derived(i, i))); };
  const DeadTime fraction = fractional_delay(best.p, covariance, x, params.period_s);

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
  return out;
}

}  // namespace mrac::ident
