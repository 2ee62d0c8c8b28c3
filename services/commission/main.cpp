// mrac-commission: identifies each joint's model (K, a, g_s, gravity offset, Coulomb friction,
// dead time, each with a standard error) within a voltage budget, a position window and a
// velocity limit, and writes a control YAML whose nominal models are the identified ones
// (docs/commissioning.md).
//   mrac-commission --in-process [--robot R]                   the simulated arm, in process
//   mrac-commission [--joints 1,2,3,4]                          live, over DDS, in place of the
//                                                               mrac-joint controllers
//   common: [--control BASE.yaml] [--out FILE.yaml] [--json FILE.json] [--voltage-limit-v 2]
//           [--window-deg 10] [--max-velocity-deg-s 60] [--excitation-s 20] [--simultaneous]
//           [--seed 1] [--drive-lag-s T1,T2,T3,T4]
// Exit codes (mrac/service/exit_codes.hpp): 0 done, 1 an abort or a runtime failure, 2 bad
// usage or a refused robot or control file.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "commission_node.hpp"
#include "commission_output.hpp"
#include "mrac/config/arm_config.hpp"
#include "mrac/config/control_config.hpp"
#include "mrac/experiment/commissioning.hpp"
#include "mrac/msg/wire.hpp"
#include "mrac/service/cli_checks.hpp"
#include "mrac/service/dds_setup.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/run_main.hpp"
#include "mrac/service/signals.hpp"
#include "mrac/sim/linearised_joint_model.hpp"

namespace {

using namespace mrac;
namespace fs = std::filesystem;

struct Options {
  bool in_process = false;
  std::string robot = "deploy/robots/arm4.yaml";
  std::string control = "deploy/control/paper.yaml";
  std::string out;
  std::string json;
  std::string joints = "1,2,3,4";
  double rate_hz = 100.0;
  double start_timeout_s = 30.0;
  bool simultaneous = false;
  experiment::CommissioningSpec spec;
};

Result<std::vector<int>> parse_joints(const std::string& list) {
  std::vector<int> ids;
  std::stringstream items(list);
  for (std::string item; std::getline(items, item, ',');) {
    if (item.size() != 1 || item[0] < '1' || item[0] > '4') {
      return fail("--joints: '" + item + "' is not a joint id 1-4");
    }
    const int id = item[0] - '0';
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) {
      return fail("--joints: joint " + item + " is listed twice");
    }
    ids.push_back(id);
  }
  if (ids.empty()) {
    return fail("--joints: no joint given");
  }
  return ids;
}

/// --drive-lag-s: four values [s], one per joint 1-4, each in [0, 1].
Result<std::array<double, 4>> parse_drive_lags(const std::string& list) {
  std::array<double, 4> lags{};
  std::stringstream items(list);
  std::size_t count = 0;
  for (std::string item; std::getline(items, item, ',');) {
    if (count == lags.size()) {
      return fail("--drive-lag-s: more than 4 values in '" + list + "'");
    }
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(value) || value < 0.0 ||
        value > 1.0) {
      return fail("--drive-lag-s: '" + item + "' is not a time constant in [0, 1] s");
    }
    lags[count++] = value;
  }
  if (count != lags.size()) {
    return fail("--drive-lag-s: need 4 values (joints 1-4), got " + std::to_string(count));
  }
  return lags;
}

Result<void> write_file(const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  file.close();
  if (!file) {
    return fail("cannot write " + path);
  }
  return {};
}

/// The control YAML with the commissioned nominal models; the standard errors as keys when the
/// control parser knows them, else as comments. The result must load as a control YAML.
Result<std::string> control_yaml(const fs::path& base_path,
                                 std::span<const ident::JointModel> models,
                                 const std::string& note) {
  std::ifstream in(base_path);
  if (!in) {
    return fail("cannot read the base control YAML " + base_path.string());
  }
  std::stringstream base;
  base << in.rdbuf();
  auto base_config = config::load_control_config_file(base_path.string());
  if (!base_config) {
    return std::unexpected(base_config.error());
  }
  std::vector<control::ReferenceModelParams> references;
  for (const control::LawParams& joint : base_config->joints) {
    references.push_back(joint.mrac_dr.mrac.reference_model);
  }
  std::optional<Error> last_error;
  for (const auto keys : {commission::StderrKeys::kAsKeys, commission::StderrKeys::kAsComments}) {
    auto text = commission::commissioned_control_yaml(base.str(), models, references, keys, note);
    if (!text) {
      return std::unexpected(text.error());
    }
    auto root = config::ConfigNode::parse(*text, "commissioned control YAML");
    auto parsed = root ? config::load_control_config(*root)
                       : Result<config::ControlConfig>(std::unexpected(root.error()));
    if (parsed) {
      for (std::size_t j = 0; j < parsed->joints.size(); ++j) {
        for (control::LawId law : {control::LawId::kMrac, control::LawId::kMracDr}) {
          if (auto ok = control::validate(law, parsed->joints[j]); !ok) {
            return fail("the commissioned model of joint " + std::to_string(j + 1) +
                        " does not fit " + std::string(control::law_name(law)) + "'s " +
                        "configured bounds: " + ok.error().message);
          }
        }
      }
      return text;
    }
    last_error = parsed.error();  // with the keys: a parser without them; else the real error
  }
  return fail("the commissioned control YAML does not load: " + last_error->message);
}

int write_outputs(const Options& options, const fs::path& root,
                  std::span<const ident::JointModel> models, const std::string& note) {
  std::printf("%s", commission::commission_table(models).c_str());
  if (!options.json.empty()) {
    if (auto ok = write_file(options.json, commission::commission_json(models)); !ok) {
      std::fprintf(stderr, "mrac-commission: %s\n", ok.error().message.c_str());
      return service::kExitFailure;
    }
  }
  if (!options.out.empty()) {
    auto text = control_yaml(service::resolve(root, options.control), models, note);
    if (!text) {
      std::fprintf(stderr, "mrac-commission: %s\n", text.error().message.c_str());
      return service::kExitFailure;
    }
    if (auto ok = write_file(options.out, *text); !ok) {
      std::fprintf(stderr, "mrac-commission: %s\n", ok.error().message.c_str());
      return service::kExitFailure;
    }
  }
  return service::kExitOk;
}

/// The check that only a simulation allows: the identified K and a against the simulator's
/// own linearised plant (never given to a law).
void print_truth_check(const sim::ArmModel& arm, std::span<const ident::JointModel> models) {
  std::printf("check against the simulator's linearised plant at the start pose:\n");
  std::printf("joint  K true    K error  a true  a error\n");
  for (const ident::JointModel& m : models) {
    const int j = m.joint_id - 1;
    sim::JointVector q;
    for (int k = 0; k < sim::kJointCount; ++k) {
      q(k) = rad_from_deg(arm.joints[static_cast<std::size_t>(k)].initial_position_deg);
    }
    const sim::LinearisedJointModel truth = sim::linearised_joint_model(arm, j, q);
    std::printf("%5d  %8.1f  %+6.1f%%  %6.2f  %+6.1f%%\n", m.joint_id, truth.gain_deg_s2_per_v,
                100.0 * (m.model.gain_deg_s2_per_v.value / truth.gain_deg_s2_per_v - 1.0),
                truth.damping_per_s,
                100.0 * (m.model.damping_per_s.value / truth.damping_per_s - 1.0));
  }
}

int run_in_process(const Options& options, const fs::path& root) {
  auto arm = config::load_arm_model_file(service::resolve(root, options.robot).string());
  if (!arm) {
    std::fprintf(stderr, "mrac-commission: %s\n", arm.error().message.c_str());
    return service::kExitBadInput;
  }
  auto models = experiment::commission_in_process(*arm, options.spec);
  if (!models) {
    std::fprintf(stderr, "mrac-commission: %s\n", models.error().message.c_str());
    return service::kExitFailure;
  }
  const int code = write_outputs(options, root, *models, "in process on " + options.robot);
  print_truth_check(*arm, *models);
  return code;
}

int run_live(const Options& options, const service::CommonOptions& common, const fs::path& root) {
  auto ids = parse_joints(options.joints);
  if (!ids) {
    std::fprintf(stderr, "mrac-commission: %s\n", ids.error().message.c_str());
    return service::kExitBadInput;
  }
  experiment::CommissioningSpec spec = options.spec;
  spec.control_period_s = 1.0 / options.rate_hz;
  std::vector<std::unique_ptr<mrac::dds::Participant>> participants;
  std::vector<commission::LiveJoint> joints;
  std::vector<ident::JointCommissioner> commissioners;
  for (std::size_t i = 0; i < ids->size(); ++i) {
    const int id = (*ids)[i];
    ident::JointCommissioningParams params =
        experiment::joint_commissioning_params(spec, static_cast<int>(i));
    params.estimator.drive_lag_s = spec.drive_lag_s[static_cast<std::size_t>(id - 1)];
    auto commissioner = ident::JointCommissioner::create(id, params);
    if (!commissioner) {
      std::fprintf(stderr, "mrac-commission: %s\n", commissioner.error().message.c_str());
      return service::kExitBadInput;
    }
    auto participant = service::make_participant(common, service::joint_process_name(id));
    if (!participant) {
      spdlog::error("{}", participant.error().message);
      return service::kExitFailure;
    }
    joints.push_back({id, participant->get()});
    commissioners.push_back(std::move(*commissioner));
    participants.push_back(std::move(*participant));
  }
  service::install_stop_handlers();
  commission::CommissionNode node(std::move(joints), std::move(commissioners), options.rate_hz,
                                  options.start_timeout_s);
  if (auto ok = node.configure(); !ok) {
    spdlog::error("{}", ok.error().message);
    return service::kExitFailure;
  }
  spdlog::info("commissioning joints {} at {} Hz: +-{} V, +-{} deg, {} deg/s, {} s per joint",
               options.joints, options.rate_hz, spec.bounds.voltage_limit_v,
               spec.bounds.position_window_deg, spec.bounds.max_velocity_deg_s, spec.excitation_s);
  const commission::LiveResult result = node.run();
  if (result.outcome != commission::LiveOutcome::kDone) {
    spdlog::error("commissioning {}: {}; every commanded joint was left at 0 V",
                  commission::to_string(result.outcome), result.message);
    return service::kExitFailure;
  }
  if (result.substituted_commands > 0) {
    spdlog::info(
        "{} of {} commands came late to the gateway, which applied its substitute; the "
        "fit uses the applied voltages",
        result.substituted_commands, result.cycles);
  }
  if (result.skipped_cycles > 0) {
    spdlog::warn("{} of {} cycles were missed while exciting; the fit assumes none",
                 result.skipped_cycles, result.cycles);
  }
  std::vector<ident::JointModel> models;
  for (const ident::JointCommissioner& commissioner : node.commissioners()) {
    auto model = commissioner.estimate();
    if (!model) {
      spdlog::error("{}", model.error().message);
      return service::kExitFailure;
    }
    models.push_back(*model);
  }
  return write_outputs(options, root, models, "live, joints " + options.joints);
}

service::Outcome run(service::Main& main) {
  CLI::App& app = main.app;
  const service::CommonOptions& common = main.common;
  Options options;
  ident::ExcitationBounds& bounds = options.spec.bounds;
  app.add_flag("--in-process", options.in_process, "Commission the simulated arm in this process");
  app.add_option("--robot", options.robot, "Robot YAML (in process: the simulated arm)");
  app.add_option("--control", options.control, "Base control YAML for --out");
  app.add_option("--out", options.out, "Write the commissioned control YAML here");
  app.add_option("--json", options.json, "Write the identified models as JSON here");
  app.add_option("--joints", options.joints, "Live: comma-separated joint ids to commission");
  app.add_option("--rate", options.rate_hz, "Live: control rate, Hz")
      ->check(service::control_rate());
  app.add_option("--start-timeout-s", options.start_timeout_s,
                 "Live: give up when RUNNING with every drive enabled does not come in this time")
      ->check(service::finite_range(0.1, 3600.0));
  app.add_option("--voltage-limit-v", bounds.voltage_limit_v, "Excitation voltage budget, V")
      ->check(service::finite_range(0.01, wire::kMaxVoltage_v));
  app.add_option("--window-deg", bounds.position_window_deg,
                 "Position window around the start pose, +-deg")
      ->check(service::finite_range(0.1, 90.0));
  app.add_option("--max-velocity-deg-s", bounds.max_velocity_deg_s, "Velocity limit, deg/s")
      ->check(service::finite_range(1.0, 1000.0));
  app.add_option("--excitation-s", options.spec.excitation_s, "Excitation time per joint, s")
      ->check(service::finite_range(2.0, 600.0));
  app.add_flag("--simultaneous", options.simultaneous,
               "Excite every joint at once (default: one after the other, the others held)");
  app.add_option("--seed", options.spec.seed, "Seed of the excitation's random sequence");
  std::string drive_lags;
  app.add_option(
      "--drive-lag-s", drive_lags,
      "Each joint's drive lag from its datasheet, s, divided out of the fit: T1,T2,T3,T4 "
      "(default 0,0,0,0: none; the calibrated arm's drives state "
      "0.002,0.008,0.015,0.001)");
  if (const auto code = main.start()) {
    return *code;
  }
  options.spec.sequential = !options.simultaneous;
  if (!drive_lags.empty()) {
    auto lags = parse_drive_lags(drive_lags);
    if (!lags) {
      return service::bad_input(lags.error());
    }
    options.spec.drive_lag_s = *lags;
  }
  const service::ResolvedPaths* paths = &main.paths();  // checked by start()
  if (!options.out.empty()) {
    // The base of --out is checked before anything moves, not after the excitation.
    auto base =
        config::load_control_config_file(service::resolve(paths->root, options.control).string());
    if (!base) {
      return service::bad_input(base.error());
    }
  }
  return options.in_process ? run_in_process(options, paths->root)
                            : run_live(options, common, paths->root);
}

}  // namespace

int main(int argc, char** argv) {
  return mrac::service::run_main(
      {.program = "mrac-commission",
       .about = "mrac-commission: identify each joint's model within bounds, write a control YAML",
       .logging = mrac::service::Logging::kTool,
       .report = mrac::service::Report::kStderr},
      argc, argv, run);
}
