#include "mrac/config/control_config.hpp"

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>

namespace mrac::config {
namespace {

using control::AdaptationParams;
using control::LawParams;

// One numeric key: required when `fallback` is empty.
struct NumberField {
  std::string_view key;
  double* target;
  double min;
  double max;
  std::optional<double> fallback = std::nullopt;
};

Result<void> read_numbers(const ConfigNode& node, std::initializer_list<NumberField> fields) {
  for (const NumberField& field : fields) {
    auto value = field.fallback ? node.number_or(field.key, *field.fallback, field.min, field.max)
                                : node.number(field.key, field.min, field.max);
    if (!value) {
      return std::unexpected(value.error());
    }
    *field.target = *value;
  }
  return {};
}

// Reads the child mapping `key` with `read` (g++ 12's std::expected has no and_then).
template <class Read>
auto read_child(const ConfigNode& node, std::string_view key, Read read) -> decltype(read(node)) {
  auto child = node.child(key);
  if (!child) {
    return std::unexpected(child.error());
  }
  return read(*child);
}

Result<control::ReferenceModelParams> read_reference_model(const ConfigNode& node) {
  if (auto ok = node.allow_only({"natural_frequency_rad_s", "damping_ratio"}); !ok) {
    return std::unexpected(ok.error());
  }
  control::ReferenceModelParams params;
  if (auto ok = read_numbers(
          node, {{"natural_frequency_rad_s", &params.natural_frequency_rad_s, 0.1, 1000.0},
                 {"damping_ratio", &params.damping_ratio, 0.05, 10.0}});
      !ok) {
    return std::unexpected(ok.error());
  }
  return params;
}

Result<control::PidParams> read_pid(const ConfigNode& node) {
  if (auto ok = node.allow_only({"kp_v_per_deg", "ki_v_per_deg_s", "kd_v_s_per_deg",
                                 "derivative_filter_time_constant_s"});
      !ok) {
    return std::unexpected(ok.error());
  }
  control::PidParams params;
  if (auto ok = read_numbers(node, {{"kp_v_per_deg", &params.gains.kp_v_per_deg, 0.0, 100.0},
                                    {"ki_v_per_deg_s", &params.gains.ki_v_per_deg_s, 0.0, 1000.0},
                                    {"kd_v_s_per_deg", &params.gains.kd_v_s_per_deg, 0.0, 10.0},
                                    {"derivative_filter_time_constant_s",
                                     &params.derivative_filter_time_constant_s, 0.0, 1.0, 0.0}});
      !ok) {
    return std::unexpected(ok.error());
  }
  return params;
}

Result<control::TdeNtsmParams> read_tde_ntsm(const ConfigNode& node) {
  if (auto ok = node.allow_only({"inertia_v_s2_per_deg", "exponent_a", "exponent_b",
                                 "surface_gain_c", "switching_gain_deg_s2", "boundary_layer_deg"});
      !ok) {
    return std::unexpected(ok.error());
  }
  control::TdeNtsmParams params;
  if (auto ok =
          read_numbers(node, {{"inertia_v_s2_per_deg", &params.inertia_v_s2_per_deg, 1e-9, 1.0},
                              {"surface_gain_c", &params.surface_gain_c, 1e-6, 1000.0},
                              {"switching_gain_deg_s2", &params.switching_gain_deg_s2, 0.0, 1e5},
                              {"boundary_layer_deg", &params.boundary_layer_deg, 1e-6, 1000.0}});
      !ok) {
    return std::unexpected(ok.error());
  }
  auto a = node.integer("exponent_a", 1, 99);
  auto b = node.integer("exponent_b", 1, 99);
  if (!a || !b) {
    return std::unexpected(!a ? a.error() : b.error());
  }
  params.exponent_a = static_cast<int>(*a);
  params.exponent_b = static_cast<int>(*b);
  return params;
}

Result<control::GainBounds> read_projection(const ConfigNode& node) {
  if (auto ok = node.allow_only({"k1_v_per_deg", "k2_v_s_per_deg", "phi_v_per_deg"}); !ok) {
    return std::unexpected(ok.error());
  }
  control::GainBounds bounds;
  for (const auto& [key, low, high] :
       {std::tuple{"k1_v_per_deg", &bounds.min.k1_v_per_deg, &bounds.max.k1_v_per_deg},
        {"k2_v_s_per_deg", &bounds.min.k2_v_s_per_deg, &bounds.max.k2_v_s_per_deg},
        {"phi_v_per_deg", &bounds.min.phi_v_per_deg, &bounds.max.phi_v_per_deg}}) {
    auto pair = node.numbers(key, 2, -10.0, 10.0);
    if (!pair) {
      return std::unexpected(pair.error());
    }
    if ((*pair)[0] > (*pair)[1]) {
      return std::unexpected(node.error_at(key, "[min, max] with min > max"));
    }
    *low = (*pair)[0];
    *high = (*pair)[1];
  }
  return bounds;
}

// mrac_dr's loop from the joint's measured ultimate gain (docs/mrac_dr.md); the measurement is
// both keys or neither (mrac-experiment fills it from its own ultimate-gain experiment).
Result<control::UltimateGainLoopParams> read_loop_from_ultimate_gain(const ConfigNode& node) {
  if (auto ok = node.allow_only({"gain_fraction", "max_bandwidth_fraction", "damping_ratio",
                                 "max_gain_fraction", "velocity_gain_fraction",
                                 "measured_ultimate_gain_v_per_deg", "measured_ultimate_period_s"});
      !ok) {
    return std::unexpected(ok.error());
  }
  control::UltimateGainLoopParams params;
  if (auto ok = read_numbers(
          node,
          {{"gain_fraction", &params.gain_fraction, 0.0, 1.0},
           {"max_bandwidth_fraction", &params.max_bandwidth_fraction, 0.01, 1.0,
            params.max_bandwidth_fraction},
           {"damping_ratio", &params.damping_ratio, 0.0, 10.0, params.damping_ratio},
           {"max_gain_fraction", &params.max_gain_fraction, 0.0, 1.0, params.max_gain_fraction},
           {"velocity_gain_fraction", &params.velocity_gain_fraction, 0.0, 10.0,
            params.velocity_gain_fraction}});
      !ok) {
    return std::unexpected(ok.error());
  }
  const bool has_gain = node.has("measured_ultimate_gain_v_per_deg");
  const bool has_period = node.has("measured_ultimate_period_s");
  if (has_gain != has_period) {
    return std::unexpected(
        node.error_at(has_gain ? "measured_ultimate_period_s" : "measured_ultimate_gain_v_per_deg",
                      "missing: the measurement is Ku and Tu together (mrac-zn-tune prints both)"));
  }
  if (has_gain) {
    control::UltimateGainMeasurement measured;
    if (auto ok = read_numbers(
            node, {{"measured_ultimate_gain_v_per_deg", &measured.gain_v_per_deg, 1e-6, 1e3},
                   {"measured_ultimate_period_s", &measured.period_s, 1e-4, 100.0}});
        !ok) {
      return std::unexpected(ok.error());
    }
    params.measured = measured;
  }
  return params;
}

// The keys that mrac and mrac_dr share; the nominal model and voltage limit come from outside.
Result<control::MracParams> read_mrac_common(const ConfigNode& node,
                                             const control::MracParams& defaults) {
  control::MracParams params = defaults;
  AdaptationParams& adaptation = params.adaptation;
  if (auto ok = read_numbers(node, {{"gamma1", &adaptation.gamma1, 0.0, 1000.0},
                                    {"gamma2", &adaptation.gamma2, 0.0, 1000.0},
                                    {"p12", &adaptation.p12, 0.0, 1000.0},
                                    {"p22", &adaptation.p22, 0.0, 1000.0},
                                    {"sigma_leakage", &adaptation.sigma_leakage, 0.0, 1e6, 0.0},
                                    {"e_modification", &adaptation.e_modification, 0.0, 1e6, 0.0},
                                    {"gradient_normalisation", &adaptation.gradient_normalisation,
                                     0.0, 1e6, 0.0},
                                    {"initial_gain_scale", &adaptation.initial_gain_scale, 0.0,
                                     10.0, 1.0}});
      !ok) {
    return std::unexpected(ok.error());
  }
  auto initial = node.choice("initial_gains", {"nominal", "zero"});
  if (!initial) {
    return std::unexpected(initial.error());
  }
  adaptation.initial_gains =
      *initial == "zero" ? control::InitialGains::kZero : control::InitialGains::kNominal;
  if (node.has("reference_hold")) {
    auto hold = node.choice("reference_hold", {"zero_order", "first_order"});
    if (!hold) {
      return std::unexpected(hold.error());
    }
    params.reference_model.hold =
        *hold == "first_order" ? control::InputHold::kFirstOrder : control::InputHold::kZeroOrder;
  }
  auto freeze = node.boolean_or("freeze_on_saturation", false);
  if (!freeze) {
    return std::unexpected(freeze.error());
  }
  adaptation.freeze_on_saturation = *freeze;
  if (node.has("projection")) {
    auto child = node.child("projection");
    if (!child) {
      return std::unexpected(child.error());
    }
    auto bounds = read_projection(*child);
    if (!bounds) {
      return std::unexpected(bounds.error());
    }
    adaptation.projection = *bounds;
  }
  return params;
}

Result<control::MracParams> read_mrac(const ConfigNode& node, const control::MracParams& defaults) {
  if (auto ok =
          node.allow_only({"gamma1", "gamma2", "p12", "p22", "initial_gains", "reference_hold",
                           "sigma_leakage", "e_modification", "gradient_normalisation",
                           "freeze_on_saturation", "projection", "initial_gain_scale"});
      !ok) {
    return std::unexpected(ok.error());
  }
  return read_mrac_common(node, defaults);
}

Result<control::MracDrParams> read_mrac_dr(const ConfigNode& node,
                                           const control::MracParams& defaults) {
  if (auto ok = node.allow_only({"gamma1", "gamma2", "p12", "p22", "initial_gains",
                                 "reference_hold", "sigma_leakage", "e_modification",
                                 "gradient_normalisation", "dead_zone_sigmas",
                                 "projection_confidence_sigmas", "projection_min_relative_width",
                                 "freeze_on_saturation", "projection",
                                 "disturbance_bandwidth_rad_s", "disturbance_limit_v",
                                 "adaptation_filter_time_constant_s", "nominal_gain_deg_s2_per_v",
                                 "nominal_damping_per_s", "nominal_gravity_stiffness_per_s2",
                                 "nominal_gain_stderr_deg_s2_per_v",
                                 "nominal_damping_stderr_per_s", "observer_backoff_limit_v",
                                 "observer_min_bandwidth_rad_s", "observer_command_delay_s",
                                 "initial_gain_scale", "reference_model",
                                 "loop_from_ultimate_gain", "loop_guard_error_deg",
                                 "loop_guard_budget_deg_s", "loop_guard_blend_s"});
      !ok) {
    return std::unexpected(ok.error());
  }
  control::MracDrParams params;
  // Commissioning's standard errors of K0 and a0; absent = unknown.
  for (const auto& [key, target, max] :
       {std::tuple{"nominal_gain_stderr_deg_s2_per_v",
                   &params.confidence.gain_stderr_deg_s2_per_v, 1e7},
        {"nominal_damping_stderr_per_s", &params.confidence.damping_stderr_per_s, 1e4}}) {
    if (node.has(key)) {
      auto value = node.number(key, 0.0, max);
      if (!value) {
        return std::unexpected(value.error());
      }
      *target = *value;
    }
  }
  // mrac_dr's own nominal model (a datasheet-level estimate); the joint's when absent.
  control::MracParams own_defaults = defaults;
  control::NominalJointModel& nominal = own_defaults.nominal;
  if (auto ok = read_numbers(
          node, {{"nominal_gain_deg_s2_per_v", &nominal.gain_deg_s2_per_v, 1.0, 1e7,
                  defaults.nominal.gain_deg_s2_per_v},
                 {"nominal_damping_per_s", &nominal.damping_per_s, 0.0, 1e4,
                  defaults.nominal.damping_per_s},
                 {"nominal_gravity_stiffness_per_s2", &nominal.gravity_stiffness_per_s2, -1e4, 1e4,
                  defaults.nominal.gravity_stiffness_per_s2}});
      !ok) {
    return std::unexpected(ok.error());
  }
  // mrac_dr's own reference model (its loop's stiffness); the shared one when absent.
  if (node.has("reference_model")) {
    auto reference = read_child(node, "reference_model", read_reference_model);
    if (!reference) {
      return std::unexpected(reference.error());
    }
    own_defaults.reference_model = *reference;
  }
  auto mrac = read_mrac_common(node, own_defaults);
  if (!mrac) {
    return std::unexpected(mrac.error());
  }
  params.mrac = *mrac;
  if (node.has("loop_from_ultimate_gain")) {
    auto loop = read_child(node, "loop_from_ultimate_gain", read_loop_from_ultimate_gain);
    if (!loop) {
      return std::unexpected(loop.error());
    }
    params.loop_from_ultimate_gain = *loop;
  }
  if (auto ok = read_numbers(
          node, {{"disturbance_bandwidth_rad_s", &params.disturbance_bandwidth_rad_s, 0.1, 1e4},
                 {"disturbance_limit_v", &params.disturbance_limit_v, 0.0, 10.0},
                 {"adaptation_filter_time_constant_s", &params.adaptation_filter_time_constant_s,
                  0.0, 1.0, 0.0},
                 {"dead_zone_sigmas", &params.dead_zone_sigmas, 0.0, 100.0, 0.0},
                 {"projection_confidence_sigmas", &params.confidence_box.sigmas, 0.0, 100.0, 0.0},
                 {"projection_min_relative_width", &params.confidence_box.min_relative_width, 0.0,
                  10.0, 0.25},
                 {"observer_backoff_limit_v", &params.observer_backoff_limit_v, 0.0, 10.0, 0.0},
                 {"observer_min_bandwidth_rad_s", &params.observer_min_bandwidth_rad_s, 0.1, 1e4,
                  10.0},
                 {"observer_command_delay_s", &params.observer_command_delay_s, 0.0, 0.5, 0.0},
                 {"loop_guard_error_deg", &params.loop_guard.trip_error_deg, 0.0, 90.0, 0.0},
                 {"loop_guard_budget_deg_s", &params.loop_guard.trip_budget_deg_s, 0.0, 100.0,
                  0.0},
                 {"loop_guard_blend_s", &params.loop_guard.blend_s, 0.001, 10.0, 0.05}});
      !ok) {
    return std::unexpected(ok.error());
  }
  return params;
}

Result<LawParams> read_joint(const ConfigNode& node, const ControlConfig& shared) {
  if (auto ok = node.allow_only({"nominal_gain_deg_s2_per_v", "nominal_damping_per_s",
                                 "nominal_gravity_stiffness_per_s2", "pid", "tde_ntsm", "mrac",
                                 "mrac_dr"});
      !ok) {
    return std::unexpected(ok.error());
  }
  control::MracParams defaults;
  defaults.reference_model = shared.reference_model;
  defaults.voltage_limit_v = shared.voltage_limit_v;
  if (auto ok = read_numbers(
          node, {{"nominal_gain_deg_s2_per_v", &defaults.nominal.gain_deg_s2_per_v, 1.0, 1e7},
                 {"nominal_damping_per_s", &defaults.nominal.damping_per_s, 0.0, 1e4},
                 {"nominal_gravity_stiffness_per_s2", &defaults.nominal.gravity_stiffness_per_s2,
                  -1e4, 1e4, 0.0}});
      !ok) {
    return std::unexpected(ok.error());
  }

  LawParams params;
  auto pid = read_child(node, "pid", read_pid);
  if (!pid) {
    return std::unexpected(pid.error());
  }
  params.pid = *pid;
  params.pid.voltage_limit_v = shared.voltage_limit_v;
  auto tde = read_child(node, "tde_ntsm", read_tde_ntsm);
  if (!tde) {
    return std::unexpected(tde.error());
  }
  params.tde_ntsm = *tde;
  params.tde_ntsm.voltage_limit_v = shared.voltage_limit_v;
  auto mrac =
      read_child(node, "mrac", [&](const ConfigNode& child) { return read_mrac(child, defaults); });
  if (!mrac) {
    return std::unexpected(mrac.error());
  }
  params.mrac = *mrac;
  auto mrac_dr = read_child(node, "mrac_dr",
                            [&](const ConfigNode& child) { return read_mrac_dr(child, defaults); });
  if (!mrac_dr) {
    return std::unexpected(mrac_dr.error());
  }
  params.mrac_dr = *mrac_dr;
  params.mrac_dr.loop_guard.fallback = params.pid;  // mrac_dr's loop guard falls back on it

  // Cross-field checks (odd exponents, projection holding the initial gains, ...).
  for (control::LawId id : {control::LawId::kPid, control::LawId::kTdeNtsm, control::LawId::kMrac,
                            control::LawId::kMracDr}) {
    if (auto ok = control::validate(id, params); !ok) {
      return std::unexpected(node.error_at("", ok.error().message));
    }
  }
  return params;
}

}  // namespace

Result<ControlConfig> load_control_config(const ConfigNode& root) {
  if (auto ok = root.allow_only({"voltage_limit_v", "reference_model", "joints"}); !ok) {
    return std::unexpected(ok.error());
  }
  ControlConfig config;
  config.file = root.file();
  if (auto ok = read_numbers(root, {{"voltage_limit_v", &config.voltage_limit_v, 0.01, 10.0,
                                     control::kDefaultVoltageLimit_v}});
      !ok) {
    return std::unexpected(ok.error());
  }
  auto reference = read_child(root, "reference_model", read_reference_model);
  if (!reference) {
    return std::unexpected(reference.error());
  }
  config.reference_model = *reference;
  auto joints = root.list("joints");
  if (!joints) {
    return std::unexpected(joints.error());
  }
  if (joints->empty()) {
    return std::unexpected(root.error_at("joints", "must list at least one joint"));
  }
  for (const ConfigNode& joint : *joints) {
    auto params = read_joint(joint, config);
    if (!params) {
      return std::unexpected(params.error());
    }
    config.joints.push_back(*params);
  }
  return config;
}

Result<ControlConfig> load_control_config_file(const std::string& path) {
  auto root = ConfigNode::load_file(path);
  if (!root) {
    return std::unexpected(root.error());
  }
  return load_control_config(*root);
}

Result<control::LawParams> joint_params(const ControlConfig& config, std::int64_t joint_id) {
  const auto count = static_cast<std::int64_t>(config.joints.size());
  if (joint_id < 1 || joint_id > count) {
    return fail(config.file + ": joints: the file has " + std::to_string(count) + " joint" +
                (count == 1 ? "" : "s") + ", joint " + std::to_string(joint_id) + " asked");
  }
  return config.joints[static_cast<std::size_t>(joint_id - 1)];
}

}  // namespace mrac::config
