#include "mrac/config/arm_config.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <optional>

namespace mrac::config {
namespace {

/// Reads checked numbers one after another and keeps the first error.
class NumberReader {
 public:
  explicit NumberReader(const ConfigNode& node) : node_(node) {}

  void required(std::string_view key, double min, double max, double& out) {
    if (!error_) {
      keep(node_.number(key, min, max), out);
    }
  }
  void optional(std::string_view key, double min, double max, double& out) {
    if (!error_) {
      keep(node_.number_or(key, out, min, max), out);
    }
  }
  const std::optional<Error>& error() const { return error_; }

 private:
  void keep(const Result<double>& value, double& out) {
    if (value) {
      out = *value;
    } else {
      error_ = value.error();
    }
  }

  const ConfigNode& node_;
  std::optional<Error> error_;
};

Result<void> load_joint(const ConfigNode& node, sim::JointParameters& joint) {
  if (auto known = node.allow_only({"id",
                                    "resistance_ohm",
                                    "torque_constant_nm_per_a",
                                    "rotor_inertia_kg_m2",
                                    "gear_ratio",
                                    "current_limit_a",
                                    "coulomb_friction_nm",
                                    "viscous_friction_nm_s_per_rad",
                                    "friction_smoothing_deg_s",
                                    "encoder_resolution_deg",
                                    "brake_torque_nm",
                                    "min_position_deg",
                                    "max_position_deg",
                                    "velocity_limit_deg_s",
                                    "initial_position_deg",
                                    "position_noise_deg",
                                    "drive_time_constant_s",
                                    "drive_dead_time_s",
                                    "joint_stiffness_nm_per_rad",
                                    "joint_damping_nm_s_per_rad",
                                    "backlash_deg",
                                    "static_friction_nm",
                                    "stribeck_velocity_deg_s"});
      !known) {
    return known;
  }
  NumberReader read(node);
  read.required("resistance_ohm", 1e-3, 1e3, joint.resistance_ohm);
  read.required("torque_constant_nm_per_a", 1e-4, 10.0, joint.torque_constant_nm_per_a);
  read.required("rotor_inertia_kg_m2", 0.0, 1.0, joint.rotor_inertia_kg_m2);
  read.required("gear_ratio", 1.0, 1000.0, joint.gear_ratio);
  read.required("current_limit_a", 1e-2, 100.0, joint.current_limit_a);
  read.required("coulomb_friction_nm", 0.0, 100.0, joint.coulomb_friction_nm);
  read.required("viscous_friction_nm_s_per_rad", 0.0, 100.0, joint.viscous_friction_nm_s_per_rad);
  read.required("friction_smoothing_deg_s", 1e-3, 100.0, joint.friction_smoothing_deg_s);
  read.required("encoder_resolution_deg", 1e-6, 10.0, joint.encoder_resolution_deg);
  read.required("brake_torque_nm", 0.0, 1000.0, joint.brake_torque_nm);
  read.required("min_position_deg", -360.0, 360.0, joint.min_position_deg);
  read.required("max_position_deg", -360.0, 360.0, joint.max_position_deg);
  read.required("velocity_limit_deg_s", 1.0, 1e4, joint.velocity_limit_deg_s);
  read.required("initial_position_deg", -360.0, 360.0, joint.initial_position_deg);
  // The non-ideal effects, each off when absent (docs/arm.md).
  read.optional("position_noise_deg", 0.0, 1.0, joint.position_noise_deg);
  read.optional("drive_time_constant_s", 0.0, 0.1, joint.drive_time_constant_s);
  read.optional("drive_dead_time_s", 0.0, 0.05, joint.drive_dead_time_s);
  read.optional("joint_stiffness_nm_per_rad", 0.0, 1e6, joint.joint_stiffness_nm_per_rad);
  read.optional("joint_damping_nm_s_per_rad", 0.0, 1e4, joint.joint_damping_nm_s_per_rad);
  read.optional("backlash_deg", 0.0, 5.0, joint.backlash_deg);
  read.optional("static_friction_nm", 0.0, 100.0, joint.static_friction_nm);
  read.optional("stribeck_velocity_deg_s", 1e-3, 1000.0, joint.stribeck_velocity_deg_s);
  if (read.error()) {
    return std::unexpected(*read.error());
  }
  if (joint.backlash_deg > 0.0 && joint.joint_stiffness_nm_per_rad == 0.0) {
    return std::unexpected(node.error_at(
        "backlash_deg", std::to_string(joint.backlash_deg) +
                            " needs joint_stiffness_nm_per_rad > 0 (the free play is a dead zone "
                            "in the joint's spring)"));
  }
  if (joint.joint_stiffness_nm_per_rad > 0.0 && joint.rotor_inertia_kg_m2 == 0.0) {
    return std::unexpected(node.error_at(
        "joint_stiffness_nm_per_rad",
        "a compliant joint needs rotor_inertia_kg_m2 > 0 (its motor side is a separate body)"));
  }
  if (joint.static_friction_nm > 0.0 && joint.static_friction_nm < joint.coulomb_friction_nm) {
    return std::unexpected(
        node.error_at("static_friction_nm", std::to_string(joint.static_friction_nm) +
                                                " must be 0 (off) or >= coulomb_friction_nm " +
                                                std::to_string(joint.coulomb_friction_nm)));
  }
  if (joint.min_position_deg >= joint.max_position_deg) {
    return std::unexpected(node.error_at("max_position_deg", "must be above min_position_deg"));
  }
  if (joint.initial_position_deg < joint.min_position_deg ||
      joint.initial_position_deg > joint.max_position_deg) {
    return std::unexpected(node.error_at("initial_position_deg",
                                         "must lie within [min_position_deg, max_position_deg]"));
  }
  return {};
}

Result<void> load_link(const ConfigNode& node, sim::LinkParameters& link) {
  if (auto known = node.allow_only({"id", "mass_kg", "length_m", "com_m", "inertia_x_kg_m2",
                                    "inertia_y_kg_m2", "inertia_z_kg_m2"});
      !known) {
    return known;
  }
  NumberReader read(node);
  read.required("mass_kg", 1e-3, 100.0, link.mass_kg);
  read.required("length_m", 1e-3, 10.0, link.length_m);
  read.required("com_m", 0.0, 10.0, link.com_m);
  read.required("inertia_x_kg_m2", 0.0, 10.0, link.inertia_x_kg_m2);
  read.required("inertia_y_kg_m2", 0.0, 10.0, link.inertia_y_kg_m2);
  read.required("inertia_z_kg_m2", 0.0, 10.0, link.inertia_z_kg_m2);
  if (read.error()) {
    return std::unexpected(*read.error());
  }
  if (link.com_m > link.length_m) {
    return std::unexpected(node.error_at("com_m", "must not exceed length_m"));
  }
  const double ix = link.inertia_x_kg_m2;
  const double iy = link.inertia_y_kg_m2;
  const double iz = link.inertia_z_kg_m2;
  if (ix > iy + iz || iy > ix + iz || iz > ix + iy) {
    return std::unexpected(node.error_at(
        "inertia_x_kg_m2", "principal inertias of a rigid body obey Ix <= Iy + Iz (and cyclic)"));
  }
  return {};
}

/// Fills `slots` from a list whose items carry ids first_id .. first_id + N - 1, each once.
template <class Parameters, std::size_t N, class LoadItem>
Result<void> load_by_id(const ConfigNode& arm, std::string_view key, std::int64_t first_id,
                        std::array<Parameters, N>& slots, LoadItem load_item) {
  auto items = arm.list(key);
  if (!items) {
    return std::unexpected(items.error());
  }
  if (items->size() != N) {
    return std::unexpected(arm.error_at(key, "must list exactly " + std::to_string(N) +
                                                 " entries, not " + std::to_string(items->size())));
  }
  const auto last_id = first_id + static_cast<std::int64_t>(N) - 1;
  std::array<bool, N> seen{};
  for (const ConfigNode& item : *items) {
    auto id = item.integer("id", first_id, last_id);
    if (!id) {
      return std::unexpected(id.error());
    }
    const auto slot = static_cast<std::size_t>(*id - first_id);
    if (seen[slot]) {
      return std::unexpected(item.error_at("id", "duplicate id " + std::to_string(*id)));
    }
    seen[slot] = true;
    if (auto loaded = load_item(item, slots[slot]); !loaded) {
      return loaded;
    }
  }
  return {};
}

}  // namespace

Result<sim::ArmModel> load_arm_model(const ConfigNode& root) {
  auto arm = root.child("arm");
  if (!arm) {
    return std::unexpected(arm.error());
  }
  if (auto known = arm->allow_only({"shoulder_height_m", "turret_inertia_kg_m2", "gear_efficiency",
                                    "driver_gain_v_per_v", "command_limit_v", "max_step_s",
                                    "payload_kg", "gravity_m_s2", "seed", "links", "joints"});
      !known) {
    return std::unexpected(known.error());
  }
  sim::ArmModel model;
  NumberReader read(*arm);
  read.required("shoulder_height_m", 0.0, 10.0, model.shoulder_height_m);
  read.required("turret_inertia_kg_m2", 1e-6, 100.0, model.turret_inertia_kg_m2);
  read.required("gear_efficiency", 0.01, 1.0, model.gear_efficiency);
  read.required("driver_gain_v_per_v", 0.1, 100.0, model.driver_gain_v_per_v);
  read.required("command_limit_v", 0.1, 100.0, model.command_limit_v);
  read.required("max_step_s", 1e-6, 0.5e-3, model.max_step_s);
  read.optional("payload_kg", 0.0, 10.0, model.payload_kg);
  read.optional("gravity_m_s2", 0.0, 20.0, model.gravity_m_s2);
  if (read.error()) {
    return std::unexpected(*read.error());
  }
  auto seed = arm->integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max());
  if (!seed) {
    return std::unexpected(seed.error());
  }
  model.seed = static_cast<std::uint64_t>(*seed);
  if (auto links = load_by_id(*arm, "links", 2, model.links, load_link); !links) {
    return std::unexpected(links.error());
  }
  if (auto joints = load_by_id(*arm, "joints", 1, model.joints, load_joint); !joints) {
    return std::unexpected(joints.error());
  }
  return model;
}

Result<sim::ArmModel> load_arm_model_file(const std::string& path) {
  auto root = ConfigNode::load_file(path);
  if (!root) {
    return std::unexpected(root.error());
  }
  return load_arm_model(*root);
}

}  // namespace mrac::config
