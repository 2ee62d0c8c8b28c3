#include "mrac/launch/launch_file.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <tuple>

#include "deployment_parse.hpp"
#include "mrac/config/config_node.hpp"
#include "mrac/launch/operator_args.hpp"

namespace mrac::launch {
namespace {

using config::ConfigNode;

bool is_process_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
}

Result<Variables> parse_defaults(const ConfigNode& root) {
  Variables defaults;
  if (!root.has("defaults")) {
    return defaults;
  }
  auto node = root.child("defaults");
  if (!node) {
    return std::unexpected(node.error());
  }
  auto names = node->keys();
  if (!names) {
    return std::unexpected(names.error());
  }
  for (const auto& name : *names) {
    if (!is_variable_name(name)) {
      return std::unexpected(
          node->error_at(name, "is not a variable name (letters, digits and _)"));
    }
    for (const char* reserved : kReservedVariables) {
      if (name == reserved) {
        return std::unexpected(node->error_at(name, "is set by mrac-launch itself"));
      }
    }
    const YAML::Node value = node->yaml()[name];
    if (!value.IsNull() && !value.IsScalar()) {
      return std::unexpected(node->error_at(name, "must be a single value"));
    }
    std::string text = value.IsNull() ? "" : value.Scalar();
    if (auto ok = check_variable(name, text); !ok) {
      return std::unexpected(node->error_at(name, ok.error().message));
    }
    defaults[name] = std::move(text);
  }
  return defaults;
}

Result<std::vector<std::string>> parse_args(const ConfigNode& process,
                                            const std::string& key = "args") {
  std::vector<std::string> args;
  if (!process.has(key)) {
    return args;
  }
  const YAML::Node list = process.yaml()[key];
  if (!list.IsSequence()) {
    return std::unexpected(process.error_at(key, "must be a list of arguments"));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar() && !list[i].IsNull()) {
      return std::unexpected(process.error_at(key + "[" + std::to_string(i) + "]",
                                              "must be a single value, not a list or mapping"));
    }
    args.push_back(list[i].IsNull() ? "" : list[i].Scalar());
  }
  return args;
}

Result<std::vector<int>> parse_cpus(const ConfigNode& process) {
  std::vector<int> cpus;
  if (!process.has("cpu")) {
    return cpus;
  }
  const YAML::Node node = process.yaml()["cpu"];
  if (node.IsScalar()) {
    auto cpu = process.integer("cpu", 0, 1023);
    if (!cpu) {
      return std::unexpected(cpu.error());
    }
    cpus.push_back(static_cast<int>(*cpu));
    return cpus;
  }
  auto list = process.numbers("cpu", 0, 0.0, 1023.0);
  if (!list) {
    return std::unexpected(list.error());
  }
  for (std::size_t i = 0; i < list->size(); ++i) {
    const double cpu = (*list)[i];
    if (cpu != static_cast<double>(static_cast<int>(cpu))) {
      return std::unexpected(
          process.error_at("cpu[" + std::to_string(i) + "]", "is not a whole CPU number"));
    }
    cpus.push_back(static_cast<int>(cpu));
  }
  if (cpus.empty()) {
    return std::unexpected(process.error_at("cpu", "must list at least one CPU"));
  }
  return cpus;
}

Result<RestartPolicy> parse_restart(const ConfigNode& process) {
  RestartPolicy policy;
  auto mode = process.has("restart") ? process.choice("restart", {"never", "on-failure"})
                                     : Result<std::string>("never");
  if (!mode) {
    return std::unexpected(mode.error());
  }
  policy.mode = *mode == "on-failure" ? RestartMode::kOnFailure : RestartMode::kNever;
  auto max_restarts = process.integer_or("max_restarts", policy.max_restarts, 0, 1000);
  if (!max_restarts) {
    return std::unexpected(max_restarts.error());
  }
  policy.max_restarts = static_cast<int>(*max_restarts);
  auto backoff = process.number_or("backoff_s", policy.backoff_s, 0.0, 60.0);
  if (!backoff) {
    return std::unexpected(backoff.error());
  }
  policy.backoff_s = *backoff;
  auto backoff_max =
      process.number_or("backoff_max_s", std::max(policy.backoff_max_s, *backoff), *backoff, 600.0);
  if (!backoff_max) {
    return std::unexpected(backoff_max.error());
  }
  policy.backoff_max_s = *backoff_max;
  return policy;
}

Result<ProcessSpec> parse_process(const ConfigNode& node) {
  if (!node.is_map()) {
    return std::unexpected(node.error_at("", "must be a mapping with name, exec and args"));
  }
  if (auto ok = node.allow_only({"name", "exec", "args", "cpu", "priority", "restart",
                                 "max_restarts", "backoff_s", "backoff_max_s", "ends_run",
                                 "standby", "warm_start", "warm_start_fallback", "restart_args",
                                 "security_role"});
      !ok) {
    return std::unexpected(ok.error());
  }
  ProcessSpec spec;
  spec.where = node.file() + ": " + node.path();
  auto name = node.string("name");
  if (!name) {
    return std::unexpected(name.error());
  }
  if (!is_process_name(*name)) {
    return std::unexpected(
        node.error_at("name", "'" + *name + "' must use only letters, digits, '_', '-', '.'"));
  }
  spec.name = *name;
  auto exec = node.string("exec");
  if (!exec) {
    return std::unexpected(exec.error());
  }
  if (exec->empty()) {
    return std::unexpected(node.error_at("exec", "must name an executable"));
  }
  spec.exec = *exec;
  auto args = parse_args(node);
  if (!args) {
    return std::unexpected(args.error());
  }
  auto cpus = parse_cpus(node);
  if (!cpus) {
    return std::unexpected(cpus.error());
  }
  auto priority = node.integer_or("priority", 0, 1, 99);
  if (!priority) {
    return std::unexpected(priority.error());
  }
  auto restart = parse_restart(node);
  if (!restart) {
    return std::unexpected(restart.error());
  }
  auto ends_run = node.boolean_or("ends_run", false);
  if (!ends_run) {
    return std::unexpected(ends_run.error());
  }
  auto standby = node.boolean_or("standby", false);
  if (!standby) {
    return std::unexpected(standby.error());
  }
  spec.standby = *standby;
  auto restart_args = parse_args(node, "restart_args");
  if (!restart_args) {
    return std::unexpected(restart_args.error());
  }
  spec.restart_args = std::move(*restart_args);
  // Warm start (docs/operations.md): plain mrac-joint options, checked there.
  auto warm_start = node.string_or("warm_start", "");
  if (!warm_start) {
    return std::unexpected(warm_start.error());
  }
  auto fallback = node.has("warm_start_fallback")
                      ? node.choice("warm_start_fallback", {"error", "cold"})
                      : Result<std::string>("");
  if (!fallback) {
    return std::unexpected(fallback.error());
  }
  if (!fallback->empty() && warm_start->empty()) {
    return std::unexpected(node.error_at("warm_start_fallback", "needs warm_start"));
  }
  spec.warm_start = !warm_start->empty();
  if (spec.warm_start) {
    args->insert(args->end(), {"--warm-start", *warm_start});
  }
  if (!fallback->empty()) {
    args->insert(args->end(), {"--warm-start-fallback", *fallback});
  }
  auto role = node.string_or("security_role", "");
  if (!role) {
    return std::unexpected(role.error());
  }
  const bool role_ok = std::all_of(role->begin(), role->end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  if (!role_ok) {
    return std::unexpected(node.error_at(
        "security_role", "'" + *role + "' must use only a-z, 0-9 and '_' (a make-pki role)"));
  }
  spec.security_role = *role;
  spec.args = std::move(*args);
  spec.cpus = std::move(*cpus);
  spec.priority = static_cast<int>(*priority);
  spec.restart = *restart;
  spec.ends_run = *ends_run;
  return spec;
}

bool is_joint_controller(const ProcessSpec& spec) {
  const auto slash = spec.exec.find_last_of('/');
  return spec.exec.substr(slash == std::string::npos ? 0 : slash + 1) == "mrac-joint";
}

/// The value after `--joint` in a joint controller's args, or 0 when absent or not 1-4.
int joint_of(const ProcessSpec& spec) {
  const auto it = std::find(spec.args.begin(), spec.args.end(), "--joint");
  if (it == spec.args.end() || std::next(it) == spec.args.end()) {
    return 0;
  }
  const std::string& value = *std::next(it);
  return value.size() == 1 && value[0] >= '1' && value[0] <= '4' ? value[0] - '0' : 0;
}

/// Adds each standby controller's backup process and refuses two controllers of one role for
/// one joint: their JointCommand writers would have equal ownership strength, and DDS would
/// pick one of them by GUID (docs/topics.md).
Result<void> add_standby_controllers(const ConfigNode& root, LaunchFile& file) {
  std::vector<ProcessSpec> backups;
  std::set<std::pair<int, bool>> roles;  // (joint, backup)
  const auto claim = [&](const ProcessSpec& spec, int joint, bool backup) -> Result<void> {
    if (!roles.insert({joint, backup}).second) {
      return fail(spec.where + ": joint " + std::to_string(joint) + " already has a " +
                  (backup ? "backup" : "primary") +
                  " controller: two JointCommand writers of equal ownership strength (DDS "
                  "would pick one by GUID); give one of them standby: true instead");
    }
    return {};
  };
  for (const auto& spec : file.processes) {
    if (!is_joint_controller(spec) && spec.warm_start) {
      return fail(spec.where + ".warm_start: only a joint controller (mrac-joint) has one");
    }
    if (!is_joint_controller(spec)) {
      if (spec.standby) {
        return fail(spec.where + ".standby: only a joint controller (mrac-joint) has a standby");
      }
      continue;
    }
    const int joint = joint_of(spec);
    if (joint == 0) {
      if (spec.standby) {
        return fail(spec.where + ".standby: needs '--joint N' (1-4) in args");
      }
      continue;
    }
    const bool backup =
        std::find(spec.args.begin(), spec.args.end(), "--backup") != spec.args.end();
    if (auto ok = claim(spec, joint, backup); !ok) {
      return ok;
    }
    if (!spec.standby) {
      continue;
    }
    if (backup) {
      return fail(spec.where + ".standby: the process is already a backup (--backup)");
    }
    ProcessSpec copy = spec;
    copy.name = spec.name + "-backup";
    if (!spec.security_role.empty()) {
      copy.security_role = spec.security_role + "_backup";
    }
    copy.args.emplace_back("--backup");
    copy.standby = false;
    copy.ends_run = false;
    copy.where = spec.where + " (its standby)";
    if (auto ok = claim(copy, joint, true); !ok) {
      return ok;
    }
    backups.push_back(std::move(copy));
    file.standby_joints.push_back(joint);
  }
  for (auto& copy : backups) {
    const bool taken = std::any_of(file.processes.begin(), file.processes.end(),
                                   [&](const ProcessSpec& p) { return p.name == copy.name; });
    if (taken) {
      return std::unexpected(root.error_at("processes", "'" + copy.name +
                                                            "' is the name of a standby and "
                                                            "already used by another process"));
    }
    file.processes.push_back(std::move(copy));
  }
  std::sort(file.standby_joints.begin(), file.standby_joints.end());
  return {};
}

Result<LaunchFile> parse_root(const ConfigNode& root) {
  if (auto ok = root.allow_only({"defaults", "processes", "hosts", "discovery"}); !ok) {
    return std::unexpected(ok.error());
  }
  LaunchFile file;
  file.source = root.file();
  auto defaults = parse_defaults(root);
  if (!defaults) {
    return std::unexpected(defaults.error());
  }
  file.defaults = std::move(*defaults);
  auto processes = root.list("processes");
  if (!processes) {
    return std::unexpected(processes.error());
  }
  if (processes->empty()) {
    return std::unexpected(root.error_at("processes", "must list at least one process"));
  }
  std::set<std::string> names;
  for (const auto& node : *processes) {
    auto spec = parse_process(node);
    if (!spec) {
      return std::unexpected(spec.error());
    }
    if (!names.insert(spec->name).second) {
      return std::unexpected(
          node.error_at("name", "'" + spec->name + "' is already used by another process"));
    }
    file.processes.push_back(std::move(*spec));
  }
  if (auto ok = add_standby_controllers(root, file); !ok) {
    return std::unexpected(ok.error());
  }
  auto deployment = parse_deployment(root, file.processes);
  if (!deployment) {
    return std::unexpected(deployment.error());
  }
  file.deployment = std::move(*deployment);
  return file;
}

}  // namespace

std::optional<double> restart_delay_s(const RestartPolicy& policy, int restarts_done) {
  if (policy.mode == RestartMode::kNever || restarts_done >= policy.max_restarts) {
    return std::nullopt;
  }
  double delay = policy.backoff_s;
  for (int i = 0; i < restarts_done && delay < policy.backoff_max_s; ++i) {
    delay *= 2.0;
  }
  return std::min(delay, policy.backoff_max_s);
}

Result<LaunchFile> load_launch_file(const std::string& path) {
  auto root = ConfigNode::load_file(path);
  if (!root) {
    return std::unexpected(root.error());
  }
  return parse_root(*root);
}

Result<LaunchFile> parse_launch_file(const std::string& text, const std::string& source) {
  auto root = ConfigNode::parse(text, source);
  if (!root) {
    return std::unexpected(root.error());
  }
  return parse_root(*root);
}

Result<ProcessCommand> expand_command(const ProcessSpec& process, const Variables& variables) {
  ProcessCommand command;
  auto exec = substitute(process.exec, variables);
  if (!exec) {
    return prefix(exec.error(), process.where + ".exec");
  }
  command.exec = std::move(*exec);
  for (const auto& [key, list, out] :
       {std::tuple{"args", &process.args, &command.args},
        std::tuple{"restart_args", &process.restart_args, &command.restart_args}}) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      auto arg = substitute((*list)[i], variables);
      if (!arg) {
        return prefix(arg.error(), process.where + "." + key + "[" + std::to_string(i) + "]");
      }
      if (!arg->empty()) {
        out->push_back(std::move(*arg));
      }
    }
  }
  return command;
}

}  // namespace mrac::launch
