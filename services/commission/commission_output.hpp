#pragma once
// mrac-commission's outputs (docs/commissioning.md), pure text in and out:
// - the control YAML: a base control YAML (deploy/control/paper.yaml) with every joint's
//   nominal model (the paper's MRAC and mrac_dr) replaced by the commissioned one, so that
//   every tool takes it as `--control FILE`;
// - the JSON report {"joints": [{"id", "gain_deg_s2_per_v", "gain_stderr", ...}]}.
#include <span>
#include <string>

#include "mrac/common/error.hpp"
#include "mrac/control/reference_model.hpp"
#include "mrac/ident/joint_commissioner.hpp"

namespace mrac::commission {

/// How the standard errors of K and a go into the control YAML.
enum class StderrKeys {
  kAsKeys,      ///< mrac_dr: nominal_gain_stderr_deg_s2_per_v, nominal_damping_stderr_per_s
  kAsComments,  ///< only as comments (a parser that does not know the keys)
};

/// `base` (the text of a control YAML, `joints:` a list of mappings) with the values of
/// nominal_gain_deg_s2_per_v, nominal_damping_per_s and nominal_gravity_stiffness_per_s2
/// replaced, at the joint level and under each joint's mrac_dr:, for the joints in `models`
/// (joint_id 1 is the first list entry); mrac_dr's projection box is recentred on the new model
/// (experiment::projection_around()), since its initial gains must lie in it. `references` holds
/// the base file's mrac_dr reference model of each joint (joint_id 1 first; mrac_dr may have its
/// own). A header comment says where the values came from.
/// Errors: a commissioned joint that the base file does not have.
Result<std::string> commissioned_control_yaml(
    const std::string& base, std::span<const ident::JointModel> models,
    std::span<const control::ReferenceModelParams> references, StderrKeys stderr_keys,
    const std::string& note);

/// {"joints": [{"id", "gain_deg_s2_per_v", "gain_stderr", "damping_per_s", "damping_stderr",
/// "gravity_stiffness_per_s2", "gravity_stiffness_stderr", "gravity_offset_v",
/// "coulomb_v", "coulomb_stderr", "dead_time_s", "dead_time_stderr", "residual_rms_deg",
/// "samples", "excitation": {bounds and what was reached}}]}
std::string commission_json(std::span<const ident::JointModel> models);

/// One line per joint for the terminal.
std::string commission_table(std::span<const ident::JointModel> models);

}  // namespace mrac::commission
