#include "mrac/control/joint_law.hpp"

#include <string>

namespace mrac::control {

template <class Concrete, class Params>
Result<JointLaw> JointLaw::make(const Params& params, double period_s) {
  auto law = Concrete::create(params, period_s);
  if (!law) {
    return std::unexpected(law.error());
  }
  return JointLaw(Law(std::in_place_type<Concrete>, *std::move(law)));
}

Result<void> validate(LawId id, const LawParams& params) {
  Result<void> result;
  switch (id) {
    case LawId::kPid:
      result = validate(params.pid);
      break;
    case LawId::kTdeNtsm:
      result = validate(params.tde_ntsm);
      break;
    case LawId::kMrac:
      result = validate(params.mrac);
      break;
    case LawId::kMracDr:
      result = validate(params.mrac_dr);
      break;
  }
  if (!result) {
    return prefix(result.error(), std::string(law_name(id)));
  }
  return result;
}

Result<JointLaw> JointLaw::create(LawId id, const LawParams& params, double period_s) {
  Result<JointLaw> law = fail("unknown law");
  switch (id) {
    case LawId::kPid:
      law = make<Pid>(params.pid, period_s);
      break;
    case LawId::kTdeNtsm:
      law = make<TdeNtsm>(params.tde_ntsm, period_s);
      break;
    case LawId::kMrac:
      law = make<Mrac>(params.mrac, period_s);
      break;
    case LawId::kMracDr:
      law = make<MracDr>(params.mrac_dr, period_s);
      break;
  }
  if (!law) {
    return prefix(law.error(), std::string(law_name(id)));
  }
  return law;
}

LawOutput JointLaw::step(const MeasurementDeg& measurement, const SetpointDeg& setpoint,
                         double dt_s) noexcept {
  return std::visit([&](auto& law) { return law.step(measurement, setpoint, dt_s); }, law_);
}

void JointLaw::use_applied_voltage(double applied_voltage_v) noexcept {
  std::visit(
      [&](auto& law) {
        if constexpr (requires { law.use_applied_voltage(applied_voltage_v); }) {
          law.use_applied_voltage(applied_voltage_v);
        }
      },
      law_);
}

void JointLaw::reset() noexcept {
  std::visit([](auto& law) { law.reset(); }, law_);
}

LawDiagnostics JointLaw::diagnostics() const noexcept {
  return std::visit([](const auto& law) { return law.diagnostics(); }, law_);
}

LawId JointLaw::id() const noexcept {
  // The variant's alternatives are in LawId order.
  return static_cast<LawId>(law_.index());
}

}  // namespace mrac::control
