#pragma once
// Internals of estimate_joint_model() (joint_estimator.cpp): the discrete model's equation, its
// two-stage least-squares fit at one whole-period delay (arx_fit.cpp) and its refinement on the
// multi-step prediction error (multi_step.cpp). Set-up code (allocates).
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "mrac/ident/joint_estimator.hpp"

namespace mrac::ident::detail {

// Regressors of the second difference y[n] = θ[n+1] − 2θ[n] + θ[n−1], for a dead time
// τ in [mT, (m+1)T): [θ̃[n], Δθ[n], u[n−m], u[n−m−1], u[n−m−2], u[n−m−3], 1, sgn[n], sgn[n−1],
// and the second differences of up to kMaxCoupled other joints]. Three input coefficients make
// the zero-order-hold discretisation exact for any τ in that range; the other joints' second
// differences carry the inertial coupling −(M_ik/M_ii)·θ̈_k.
// With a known drive lag T_d (EstimatorParams::drive_lag_s) its discrete pole z_d = e^{−T/T_d} is
// divided out: every position (own and coupled) and every torque-side regressor (constant,
// Coulomb signs) enters filtered by (1 − z_d·q⁻¹), the filtered positions then obey the
// mechanical second-order equation exactly, and the fourth input coefficient u[n−m−3] (the lag's
// extra order) is fitted; without a lag that column is zero (and its coefficient 0).
inline constexpr int kOwnRegressors = 9;
inline constexpr int kInputs = 4;  // u[n−m] .. u[n−m−3] at p(2) .. p(5)
inline constexpr int kConstant = 6;
inline constexpr int kSign = 7;  // sgn[n], sgn[n−1] at p(7), p(8)
inline constexpr int kRegressors = kOwnRegressors + kMaxCoupledJoints;
// Instruments (two-stage least squares): the regressors with θ taken two samples earlier, so
// that the position noise in y (at n+1, n, n−1) is not correlated with them; the other joints'
// noise is independent of this joint's, so their second differences are their own instruments.
// With a drive lag divided out, y' holds the noise of θ[n−2] too (through z_d·θ[n−2]), which the
// first instrument shares: a small noise bias remains there (not yet moved a sample earlier).
inline constexpr int kOwnInstruments = 11;
inline constexpr int kInstruments = kOwnInstruments + kMaxCoupledJoints;
using Vector = Eigen::Matrix<double, kRegressors, 1>;
using Matrix = Eigen::Matrix<double, kRegressors, kRegressors>;
using InstrumentVector = Eigen::Matrix<double, kInstruments, 1>;
using InstrumentMatrix = Eigen::Matrix<double, kInstruments, kInstruments>;
using CrossMatrix = Eigen::Matrix<double, kInstruments, kRegressors>;
inline constexpr std::size_t kMinSamples = 50;

inline constexpr std::ptrdiff_t kFirstRow = 4;  // the first n with every lag of the instruments

/// The lag's discrete pole e^{−T/T_d}; 0 without a lag.
double drive_lag_pole(const EstimatorParams& params) noexcept;

struct Fit {
  Vector p = Vector::Zero();
  std::vector<double> theta;            // the positions the equation is in (lag filtered)
  Eigen::MatrixXd regressors;           // row r is n = kFirstRow + r
  Matrix information = Matrix::Zero();  // ΦᵀPzΦ
  double rss = std::numeric_limits<double>::infinity();
  std::size_t samples = 0;
  bool ok = false;
};

/// The fit at whole-period delay m (`coupled`: the other joints' positions). `ok` is false
/// with too few samples or a singular problem.
Fit fit_at_delay(std::span<const double> theta, std::span<const double> u,
                 std::span<const std::span<const double>> coupled, std::ptrdiff_t m,
                 const EstimatorParams& params);

/// The multi-step output error (`theta`: the fit's own, Fit::theta) of the discrete model `p`
/// (multiple shooting): in each window of `horizon` steps θ̂ is simulated with the recorded inputs
/// (commands, Coulomb signs, the other joints' accelerations) from the two initial positions that
/// fit the window best (a 2×2 least-squares problem per window, since θ̂ is affine in them), and
/// compared with the measured θ. Estimating the initial positions, instead of taking the noisy
/// measured ones, keeps the position noise from biasing the fit; `estimate_initial` false takes the
/// measured ones (biased by the noise, but on the calibrated arm's compliant joints the better fit,
/// docs/commissioning.md).
Eigen::VectorXd prediction_errors(const Vector& p, const Fit& fit, std::span<const double> theta,
                                  std::ptrdiff_t horizon, bool estimate_initial);

/// Levenberg–Marquardt on the multi-step prediction error, from `fit.p`: weights the band
/// where the rigid model holds more than the one-step (second-difference) equation does.
Vector refine_multi_step(const Fit& fit, std::span<const double> theta, std::ptrdiff_t horizon,
                         bool estimate_initial);

}  // namespace mrac::ident::detail
