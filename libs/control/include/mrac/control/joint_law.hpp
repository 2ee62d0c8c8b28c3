#pragma once
/// One joint's control law, selected by name: what services hold.
#include <optional>
#include <utility>
#include <variant>

#include "mrac/common/error.hpp"
#include "mrac/control/adapted_state.hpp"
#include "mrac/control/mrac.hpp"
#include "mrac/control/mrac_dr.hpp"
#include "mrac/control/pid.hpp"
#include "mrac/control/tde_ntsm.hpp"
#include "mrac/control/types.hpp"

namespace mrac::control {

/// The parameters of every law for one joint (as deploy/control/*.yaml gives them).
struct LawParams {
  PidParams pid;
  TdeNtsmParams tde_ntsm;
  MracParams mrac;
  MracDrParams mrac_dr;
};

Result<void> validate(LawId id, const LawParams& params);

/// A value type holding one of the four laws (no heap).
class JointLaw {
 public:
  /// Validates the chosen law's parameters; `period_s` is the control period.
  static Result<JointLaw> create(LawId id, const LawParams& params, double period_s);

  /// Real-time: no allocation, locks or I/O.
  LawOutput step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                 double dt_s) noexcept;
  /// While this law's output is not applied (a silent controller: shadowing before a
  /// takeover), the voltage the drive applied over the last period, for the laws that estimate
  /// from their own past command (mrac_dr's disturbance observer); the others ignore it. Call
  /// before step(). Real-time: no allocation, locks or I/O.
  void use_applied_voltage(double applied_voltage_v) noexcept;
  /// Real-time: no allocation, locks or I/O.
  void reset() noexcept;
  LawDiagnostics diagnostics() const noexcept;
  LawId id() const noexcept;

  /// The adapted state of mrac and mrac_dr; nullopt for pid and tde_ntsm, which learn nothing.
  /// Real-time: no allocation, locks or I/O.
  std::optional<AdaptedState> adapted_state() const noexcept;
  /// reset(), then continues from `state`'s learned part; false, and nothing changed, for a
  /// law without one or a non-finite state.
  /// Real-time: no allocation, locks or I/O.
  bool restore(const AdaptedState& state) noexcept;
  /// Whether `state` may be restored into this law: finite, adapted against the nominal model
  /// this law is configured with, and gains within the law's projection box (or, without one,
  /// within kWarmStartGainFactor × the largest ideal gain). The error names the field.
  Result<void> check_adapted_state(const AdaptedState& state) const;

 private:
  using Law = std::variant<Pid, TdeNtsm, Mrac, MracDr>;
  explicit JointLaw(Law law) : law_(std::move(law)) {}
  template <class Concrete, class Params>
  static Result<JointLaw> make(const Params& params, double period_s);

  Law law_;
};

}  // namespace mrac::control
