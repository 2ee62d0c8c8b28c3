#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

#include "arx_fit.hpp"

namespace mrac::ident::detail {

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

}  // namespace mrac::ident::detail
