#include <fmt/format.h>

#include "mrac/config/config_node.hpp"
#include "mrac/config/warm_start.hpp"

namespace mrac::config {

std::string format_warm_start(const WarmStartRecord& r) {
  const control::AdaptedState& s = r.state;
  return fmt::format(
      "# mrac-joint adapted state (docs/operations.md, warm start)\n"
      "format: {}\n"
      "joint: {}\n"
      "law: {}\n"
      "saved_ns: {}\n"
      "k1_v_per_deg: {:.17g}\n"
      "k2_v_s_per_deg: {:.17g}\n"
      "phi_v_per_deg: {:.17g}\n"
      "disturbance_estimate_deg_s2: {:.17g}\n"
      "model:\n"
      "  gain_deg_s2_per_v: {:.17g}\n"
      "  damping_per_s: {:.17g}\n"
      "  gravity_stiffness_per_s2: {:.17g}\n",
      kWarmStartFormat, r.joint_id, control::law_name(r.law), r.saved_ns, s.gains.k1_v_per_deg,
      s.gains.k2_v_s_per_deg, s.gains.phi_v_per_deg, s.disturbance_estimate_deg_s2,
      s.model.gain_deg_s2_per_v, s.model.damping_per_s, s.model.gravity_stiffness_per_s2);
}

namespace {

// Reads `key` of `node` into `out`; false with `error` set when it is missing or bad.
bool read(const ConfigNode& node, const char* key, double& out, Error& error) {
  auto value = node.number(key);
  if (!value) {
    error = value.error();
    return false;
  }
  out = *value;
  return true;
}

Result<WarmStartRecord> read_record(const ConfigNode& root) {
  if (auto ok =
          root.allow_only({"format", "joint", "law", "saved_ns", "k1_v_per_deg", "k2_v_s_per_deg",
                           "phi_v_per_deg", "disturbance_estimate_deg_s2", "model"});
      !ok) {
    return std::unexpected(ok.error());
  }
  if (auto format = root.choice("format", {kWarmStartFormat}); !format) {
    return std::unexpected(format.error());
  }
  auto joint = root.integer("joint", 1, 4);
  if (!joint) {
    return std::unexpected(joint.error());
  }
  auto law = root.choice("law", {"pid", "tde_ntsm", "mrac", "mrac_dr"});
  if (!law) {
    return std::unexpected(law.error());
  }
  auto saved = root.integer("saved_ns", 0);
  if (!saved) {
    return std::unexpected(saved.error());
  }
  auto model = root.child("model");
  if (!model) {
    return std::unexpected(model.error());
  }
  if (auto ok =
          model->allow_only({"gain_deg_s2_per_v", "damping_per_s", "gravity_stiffness_per_s2"});
      !ok) {
    return std::unexpected(ok.error());
  }
  WarmStartRecord r;
  r.joint_id = static_cast<int>(*joint);
  r.law = *control::parse_law_id(*law);
  r.saved_ns = *saved;
  control::AdaptedState& s = r.state;
  Error error;
  if (!read(root, "k1_v_per_deg", s.gains.k1_v_per_deg, error) ||
      !read(root, "k2_v_s_per_deg", s.gains.k2_v_s_per_deg, error) ||
      !read(root, "phi_v_per_deg", s.gains.phi_v_per_deg, error) ||
      !read(root, "disturbance_estimate_deg_s2", s.disturbance_estimate_deg_s2, error) ||
      !read(*model, "gain_deg_s2_per_v", s.model.gain_deg_s2_per_v, error) ||
      !read(*model, "damping_per_s", s.model.damping_per_s, error) ||
      !read(*model, "gravity_stiffness_per_s2", s.model.gravity_stiffness_per_s2, error)) {
    return std::unexpected(error);
  }
  return r;
}

}  // namespace

Result<WarmStartRecord> parse_warm_start(const std::string& text, const std::string& source) {
  auto root = ConfigNode::parse(text, source);
  if (!root) {
    return std::unexpected(root.error());
  }
  return read_record(*root);
}

Result<WarmStartRecord> load_warm_start_file(const std::string& path) {
  auto root = ConfigNode::load_file(path);
  if (!root) {
    return std::unexpected(root.error());
  }
  return read_record(*root);
}

Result<void> check_warm_start(const WarmStartRecord& record, int joint_id,
                              const control::JointLaw& law, const std::string& source) {
  if (record.joint_id != joint_id) {
    return fail(fmt::format("{}: joint: the state is joint {}'s, this controller is joint {}'s",
                            source, record.joint_id, joint_id));
  }
  if (record.law != law.id()) {
    return fail(fmt::format("{}: law: the state is {}'s, this controller runs {}", source,
                            control::law_name(record.law), control::law_name(law.id())));
  }
  if (auto ok = law.check_adapted_state(record.state); !ok) {
    return prefix(ok.error(), source);
  }
  return {};
}

}  // namespace mrac::config
