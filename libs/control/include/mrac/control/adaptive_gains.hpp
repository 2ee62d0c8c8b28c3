#pragma once
/// The adaptive part of MRAC: the gains of eq. (9) and their update law, eq. (12).
#include <Eigen/Core>
#include <optional>

#include "mrac/common/error.hpp"

namespace mrac::control {

/// A joint seen as θ̈ = −a·θ̇ + g_s·θ + K·u (deg, volts): the nominal model at the initial pose,
/// eq. (4) with the gravity term linearised there (g_s > 0 when gravity pulls the joint away
/// from upright).
struct NominalJointModel {
  double gain_deg_s2_per_v = 0.0;         ///< K
  double damping_per_s = 0.0;             ///< a
  double gravity_stiffness_per_s2 = 0.0;  ///< g_s
};

/// u = k1·θ + k2·θ̇ + φ·r, eq. (9).
struct AdaptiveGains {
  double k1_v_per_deg = 0.0;
  double k2_v_s_per_deg = 0.0;
  double phi_v_per_deg = 0.0;
};

/// The gains that make θ̈ = −a·θ̇ + K·u match the reference model (eq. 7):
/// k1 = −ωn²/K, k2 = (a − 2ξωn)/K, φ = ωn²/K.
AdaptiveGains ideal_gains(double gain_deg_s2_per_v, double damping_per_s,
                          double natural_frequency_rad_s, double damping_ratio) noexcept;
/// The same for θ̈ = −a·θ̇ + g_s·θ + K·u: k1 = −(ωn² + g_s)/K, k2 = (a − 2ξωn)/K, φ = ωn²/K.
AdaptiveGains ideal_gains(const NominalJointModel& nominal, double natural_frequency_rad_s,
                          double damping_ratio) noexcept;

enum class InitialGains {
  kZero,     ///< the paper's textbook start: far too slow with the Table 1 rates
  kNominal,  ///< ideal_gains() of the nominal joint model
};

/// Box for parameter projection: every gain stays within [min, max].
struct GainBounds {
  AdaptiveGains min;
  AdaptiveGains max;
};

/// eq. (12) with s = p12·e1 + p22·e2 (eᵀP·b, with the unknown b absorbed into γ).
/// Every robustness option is off by default.
struct AdaptationParams {
  double gamma1 = 0.0;  ///< rate of k̂ (paper units: deg, s, V)
  double gamma2 = 0.0;  ///< rate of φ̂
  double p12 = 0.0;
  double p22 = 0.0;
  InitialGains initial_gains = InitialGains::kNominal;
  /// σ-modification: adds −γ·σ·(ĝ − ĝ0) to eq. (12), pulling the gains back to the prior ĝ0
  /// (the initial gains unless the law names another). Bounds the gains under a persistent
  /// disturbance. 0 = off.
  double sigma_leakage = 0.0;
  /// e-modification (Narendra and Annaswamy): adds −γ·ν·|s|·(ĝ − ĝ0), a leakage that vanishes
  /// with the error, so it does not bias converged gains as σ does. ν [1/deg]; 0 = off.
  double e_modification = 0.0;
  /// Normalised gradient: the s·w term of eq. (12) is divided by m² = 1 + κ·|w|², so the step
  /// does not grow with the regressor's size (fast motion, noise). κ [1/deg²]; 0 = off.
  double gradient_normalisation = 0.0;
  /// The initial gains are this × the ones `initial_gains` names: a poor start, for tests and
  /// experiments. The prior ĝ0 of the leakage is not scaled.
  double initial_gain_scale = 1.0;
  /// Parameter projection onto a box; nullopt = off.
  std::optional<GainBounds> projection;
  /// No adaptation while the command saturates (the error is then not the gains' fault).
  bool freeze_on_saturation = false;
};

Result<void> validate(const AdaptationParams& params);

/// Gains ĝ = [k̂1 k̂2 φ̂] and their forward-Euler update. Regressor w = [θ θ̇ r].
class GainAdaptation {
 public:
  /// `initial` must lie within the projection box when projection is on.
  static Result<GainAdaptation> create(const AdaptationParams& params,
                                       const AdaptiveGains& initial);
  /// The same with the leakage pulling towards `prior` instead of the initial gains.
  static Result<GainAdaptation> create(const AdaptationParams& params,
                                       const AdaptiveGains& initial, const AdaptiveGains& prior);

  /// ĝ·w [V]. Real-time: no allocation, locks or I/O.
  double command_v(const Eigen::Vector3d& regressor) const noexcept {
    return gains_.dot(regressor);
  }
  /// s for the error e = x − xm. Real-time: no allocation, locks or I/O.
  double sliding_error(const Eigen::Vector2d& error) const noexcept {
    return params_.p12 * error(0) + params_.p22 * error(1);
  }
  /// ĝ += −Γ·(s·w/m² + (σ + ν·|s|)·(ĝ − ĝ0))·dt_s, then projection; skipped while
  /// `saturated` if frozen.
  /// Real-time: no allocation, locks or I/O.
  void adapt(double sliding_error, const Eigen::Vector3d& regressor, double dt_s,
             bool saturated) noexcept;
  /// Back to the initial gains. Real-time: no allocation, locks or I/O.
  void reset() noexcept { gains_ = initial_; }
  /// Continues from `gains`, projected onto the box when projection is on.
  /// Real-time: no allocation, locks or I/O.
  void set_gains(const AdaptiveGains& gains) noexcept;

  AdaptiveGains gains() const noexcept { return {gains_(0), gains_(1), gains_(2)}; }
  const AdaptationParams& params() const noexcept { return params_; }

 private:
  GainAdaptation() = default;

  AdaptationParams params_{};
  Eigen::Vector3d rates_ = Eigen::Vector3d::Zero();  // diag(Γ) = [γ1 γ1 γ2]
  Eigen::Vector3d initial_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prior_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gains_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lower_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper_ = Eigen::Vector3d::Zero();
};

}  // namespace mrac::control
