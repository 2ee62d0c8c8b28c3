#include "arx_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>

namespace mrac::ident::detail {

double drive_lag_pole(const EstimatorParams& params) noexcept {
  return params.drive_lag_s > 0.0 ? std::exp(-params.period_s / params.drive_lag_s) : 0.0;
}

Fit fit_at_delay(std::span<const double> raw_theta, std::span<const double> u,
                 std::span<const std::span<const double>> coupled, std::ptrdiff_t m,
                 const EstimatorParams& params) {
  const double deadband_deg = params.sign_deadband_deg_s * params.period_s;
  const double pole = drive_lag_pole(params);
  const auto filtered = [pole](std::span<const double> x) {  // (1 − z_d·q⁻¹)·x
    std::vector<double> out(x.size());
    for (std::size_t n = 0; n < x.size(); ++n) {
      out[n] = x[n] - pole * (n > 0 ? x[n - 1] : x[n]);
    }
    return out;
  };
  Fit fit;
  fit.theta = filtered(raw_theta);
  const std::span<const double> theta = fit.theta;
  std::array<std::vector<double>, kMaxCoupledJoints> coupled_filtered;
  for (std::size_t k = 0; k < coupled.size(); ++k) {
    coupled_filtered[k] = filtered(coupled[k]);
  }
  const auto at = [&](std::span<const double> x, std::ptrdiff_t k) {
    return x[static_cast<std::size_t>(k)];
  };
  const auto input = [&](std::ptrdiff_t k) { return k >= 0 ? at(u, k) : 0.0; };
  const auto raw_sign = [&](std::ptrdiff_t n) {
    const double step = at(raw_theta, n) - at(raw_theta, n - 1);
    return std::abs(step) < deadband_deg ? 0.0 : (step > 0.0 ? 1.0 : -1.0);
  };
  const auto sign_of_step = [&](std::ptrdiff_t n) {
    return raw_sign(n) - (n >= 2 ? pole * raw_sign(n - 1) : 0.0);
  };
  const double constant = 1.0 - pole;
  const double last_input = pole > 0.0 ? 1.0 : 0.0;  // u[n−m−3] only with a lag
  const double start_deg = theta.front();
  const auto count = static_cast<std::ptrdiff_t>(theta.size());
  const std::ptrdiff_t first = kFirstRow;
  const std::ptrdiff_t rows = std::max<std::ptrdiff_t>(0, count - 1 - first);
  Eigen::MatrixXd regressors(rows, kRegressors);
  Eigen::MatrixXd instruments(rows, kInstruments);
  Eigen::VectorXd second_differences(rows);
  for (std::ptrdiff_t n = first; n + 1 < count; ++n) {
    Vector phi = Vector::Zero();
    phi.head<kOwnRegressors>() << at(theta, n) - start_deg, at(theta, n) - at(theta, n - 1),
        input(n - m), input(n - m - 1), input(n - m - 2), last_input * input(n - m - 3), constant,
        sign_of_step(n), sign_of_step(n - 1);
    InstrumentVector z = InstrumentVector::Zero();
    z.head<kOwnInstruments>() << at(theta, n - 2) - start_deg, at(theta, n - 2) - at(theta, n - 3),
        at(theta, n - 3) - at(theta, n - 4), input(n - m), input(n - m - 1), input(n - m - 2),
        input(n - m + 1), input(n - m - 3), constant, sign_of_step(n - 2), sign_of_step(n - 3);
    for (std::size_t k = 0; k < static_cast<std::size_t>(kMaxCoupledJoints); ++k) {
      const double second_difference = k < coupled.size() ? at(coupled_filtered[k], n + 1) -
                                                                2.0 * at(coupled_filtered[k], n) +
                                                                at(coupled_filtered[k], n - 1)
                                                          : 0.0;
      phi(kOwnRegressors + static_cast<int>(k)) = second_difference;
      z(kOwnInstruments + static_cast<int>(k)) = second_difference;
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

}  // namespace mrac::ident::detail
