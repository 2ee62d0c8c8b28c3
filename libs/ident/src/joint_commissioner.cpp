#include "mrac/ident/joint_commissioner.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mrac::ident {

Result<JointCommissioner> JointCommissioner::create(int joint_id,
                                                    const JointCommissioningParams& params) {
  const std::string joint = "joint " + std::to_string(joint_id);
  if (auto ok = validate(params.excitation); !ok) {
    return prefix(ok.error(), joint + ": excitation");
  }
  if (auto ok = validate(params.estimator); !ok) {
    return prefix(ok.error(), joint + ": estimator");
  }
  return JointCommissioner(joint_id, params);
}

JointCommissioner::JointCommissioner(int joint_id, const JointCommissioningParams& params)
    : joint_id_(joint_id), params_(params), generator_(params.excitation) {
  const auto capacity = static_cast<std::size_t>(
                            std::ceil(params.excitation.duration_s / params.estimator.period_s)) +
                        2;
  position_deg_.reserve(capacity);
  voltage_v_.reserve(capacity);
  for (auto& other : other_positions_deg_) {
    other.reserve(capacity);
  }
}

ExcitationOutput JointCommissioner::step(double time_s, double position_deg,
                                         std::span<const double> other_positions_deg,
                                         double neighbour_bound_use) noexcept {
  ExcitationOutput out = generator_.step(time_s, position_deg, neighbour_bound_use);
  out.voltage_v = std::round(out.voltage_v * 1000.0) / 1000.0;  // the wire's resolution
  last_step_recorded_ = false;
  if (out.status != ExcitationStatus::kExciting ||
      position_deg_.size() >= position_deg_.capacity()) {
    return out;
  }
  if (position_deg_.empty()) {
    other_count_ = std::min(other_positions_deg.size(), other_positions_deg_.size());
  }
  // Within the reserved capacity: no allocation.
  position_deg_.push_back(position_deg);
  voltage_v_.push_back(out.voltage_v);
  for (std::size_t k = 0; k < other_count_; ++k) {
    other_positions_deg_[k].push_back(
        k < other_positions_deg.size() ? other_positions_deg[k] : other_positions_deg_[k].back());
  }
  last_step_recorded_ = true;
  return out;
}

Result<JointModel> JointCommissioner::estimate() const {
  std::array<std::span<const double>, kMaxCoupledJoints> others;
  for (std::size_t k = 0; k < other_count_; ++k) {
    others[k] = other_positions_deg_[k];
  }
  auto model = estimate_joint_model(position_deg_, voltage_v_,
                                    std::span(others.data(), other_count_), params_.estimator);
  if (!model) {
    return prefix(model.error(), "joint " + std::to_string(joint_id_));
  }
  return JointModel{.joint_id = joint_id_,
                    .model = *model,
                    .excitation = generator_.summary(),
                    .excitation_params = params_.excitation};
}

JointsCycle step_joints(std::span<JointCommissioner> joints, double time_s,
                        std::span<const double> position_deg,
                        std::span<double> voltage_v) noexcept {
  const std::size_t count = std::min({joints.size(), position_deg.size(), voltage_v.size(),
                                      static_cast<std::size_t>(kMaxCoupledJoints) + 1});
  std::array<double, kMaxCoupledJoints> others_deg{};
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t k = 0;
    double neighbour_use = 0.0;
    for (std::size_t other = 0; other < count; ++other) {
      if (other != i) {
        others_deg[k++] = position_deg[other];
        neighbour_use = std::max(neighbour_use, joints[other].bound_use());
      }
    }
    const ExcitationOutput out =
        joints[i].step(time_s, position_deg[i], std::span(others_deg.data(), k), neighbour_use);
    if (is_abort(out.status)) {
      std::fill(voltage_v.begin(), voltage_v.end(), 0.0);
      return {static_cast<int>(i), out.status};
    }
    voltage_v[i] = out.voltage_v;
  }
  return {};
}

}  // namespace mrac::ident
