#include "launcher.hpp"

#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "host_share.hpp"
#include "mrac/common/clock.hpp"
#include "mrac/launch/operator_args.hpp"
#include "mrac/service/paths.hpp"
#include "mrac/service/signals.hpp"
#include "spawn.hpp"

namespace mrac::launcher {
namespace {

namespace fs = std::filesystem;

constexpr auto kPollInterval = std::chrono::milliseconds(10);
constexpr double kKillWait_s = 5.0;
constexpr double kTimeoutPerTrajectorySecond = 3.0;
constexpr double kTimeoutMargin_s = 120.0;
constexpr double kTimeoutWithoutDuration_s = 3600.0;

std::int64_t ns_from_s(double s) { return static_cast<std::int64_t>(s * 1e9); }

std::string signal_name(int signal_number) {
  const char* abbrev = sigabbrev_np(signal_number);
  return abbrev != nullptr ? "SIG" + std::string(abbrev)
                           : "signal " + std::to_string(signal_number);
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) {
    return "exit code " + std::to_string(WEXITSTATUS(status));
  }
  if (WIFSIGNALED(status)) {
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           signal_name(WTERMSIG(status)) + ")";
  }
  return "wait status " + std::to_string(status);
}

std::string shell_quote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\"'$\\;&|<>*?()") == std::string::npos) {
    return arg;
  }
  std::string out = "'";
  for (const char c : arg) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

std::string command_line(const launch::ProcessCommand& command) {
  std::string out = shell_quote(command.exec);
  for (const auto& arg : command.args) {
    out += " " + shell_quote(arg);
  }
  return out;
}

void add_failure(launch::ProcessRun& record, const std::string& what) {
  record.failure += (record.failure.empty() ? "" : "; ") + what;
}

Result<void> write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out.good()) {
      return fail("cannot write '" + tmp + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    return fail("cannot rename '" + tmp + "': " + ec.message());
  }
  return {};
}

/// DDS Security of the run: the make-pki folder (absolute) and the protection, from the
/// variables `secure` and `protection`; secure "" = off.
struct Security {
  std::string dir;
  std::string protection = "SIGN";
};

/// The make-pki role of a process: its `security_role`, else its name with '-' as '_'.
std::string role_of(const launch::ProcessSpec& spec) {
  if (!spec.security_role.empty()) {
    return spec.security_role;
  }
  std::string role = spec.name;
  std::replace(role.begin(), role.end(), '-', '_');
  return role;
}

/// Checks the role's files with make-pki --check (missing, expired, not verifying) before
/// anything starts; the error names the process, the role and the file.
Result<void> check_role_files(const std::string& root, const Security& security,
                              const std::string& role, const std::string& where) {
  const std::string command = shell_quote(root + "/deploy/security/make-pki") + " --check " +
                              shell_quote(security.dir) + " " + shell_quote(role) + " " +
                              shell_quote(security.protection) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return fail(where + ": cannot run deploy/security/make-pki --check");
  }
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) {
    output += buffer;
  }
  const int status = pclose(pipe);
  if (status != 0) {
    while (!output.empty() && output.back() == '\n') {
      output.pop_back();
    }
    return fail(where + " (--secure): " + (output.empty() ? "make-pki --check failed" : output));
  }
  return {};
}

}  // namespace

Result<std::unique_ptr<Launcher>> Launcher::configure(const LauncherOptions& options) {
  auto file = launch::load_launch_file(options.launch_file);
  if (!file) {
    return std::unexpected(file.error());
  }
  auto root = service::project_root(options.root);
  if (!root) {
    return std::unexpected(root.error());
  }
  std::unique_ptr<Launcher> self(new Launcher(options));
  self->launch_file_ = fs::absolute(options.launch_file).lexically_normal().string();

  launch::Variables vars = file->defaults;
  if (!vars.contains("out")) {
    vars["out"] = "out/run";
  }
  for (const auto& o : options.overrides) {
    if (o.option == "--set") {
      if (!launch::is_variable_name(o.variable)) {
        return fail("--set: '" + o.variable + "' is not a variable name (use NAME=VALUE)");
      }
      for (const char* reserved : launch::kReservedVariables) {
        if (o.variable == reserved) {
          return fail("--set: '" + o.variable + "' is set by mrac-launch itself");
        }
      }
      if (!vars.contains(o.variable)) {
        std::string known;
        for (const auto& [name, value] : vars) {
          known += (known.empty() ? "" : ", ") + name;
        }
        return fail("--set: '" + o.variable + "' is not a variable of " + options.launch_file +
                    " (its variables: " + known + ")");
      }
    }
    if (auto ok = launch::check_variable(o.variable, o.value); !ok) {
      return fail(o.option + ": " + ok.error().message);
    }
    vars[o.variable] = o.value;
  }
  vars["out"] = fs::absolute(vars["out"]).lexically_normal().string();
  vars["root"] = root->string();
  vars["bin"] = service::executable_dir().string();
  launch::derive_variables(vars, file->standby_joints);
  self->lockstep_ = vars.contains("lockstep") && vars["lockstep"] == "true";
  self->out_dir_ = vars["out"];
  self->logs_dir_ = self->out_dir_ + "/logs";

  if (options.timeout_s) {
    self->timeout_ns_ = ns_from_s(*options.timeout_s);
  } else if (vars.contains("duration_s")) {
    const double duration_s = launch::parse_number(vars["duration_s"]).value_or(0.0);
    // duration 0: the planner runs until it is stopped, and so does the launch.
    self->timeout_ns_ = duration_s > 0.0
                            ? ns_from_s(kTimeoutPerTrajectorySecond * duration_s + kTimeoutMargin_s)
                            : 0;
  } else {
    self->timeout_ns_ = ns_from_s(kTimeoutWithoutDuration_s);
  }

  if (file->deployment && options.host.empty()) {
    self->hosts_plan_ = what_to_run_where(*file, options.argv);
    return self;
  }
  // One host: the launch file's dds_profile (default or --set) if it has one. Hosts: each
  // process's generated profile, which no variable may override.
  const bool profile_from_file = !file->deployment && vars.contains("dds_profile");
  if (file->deployment && vars.contains("dds_profile")) {
    return fail(options.launch_file +
                ": dds_profile: a deployment file's profiles are generated per process in "
                "<out>/dds/ from its hosts; remove the variable");
  }
  auto share = host_share(*file, options.host, root->string(), self->out_dir_);
  if (!share) {
    return std::unexpected(share.error());
  }
  auto servers = discovery_servers(*file, share->host, self->out_dir_, share->files);
  if (!servers) {
    return std::unexpected(servers.error());
  }
  for (const auto& generated : share->files) {
    self->generated_.emplace_back(generated.path, generated.text);
  }
  vars["host"] = share->host;
  vars["host_address"] = share->address;
  Security security;
  if (vars.contains("secure") && !vars["secure"].empty()) {
    security.dir = fs::absolute(vars["secure"]).lexically_normal().string();
  }
  if (vars.contains("protection")) {
    security.protection = vars["protection"];
  }
  std::vector<launch::ProcessSpec> specs = std::move(*servers);  // discovery first
  std::vector<std::string> profiles(specs.size());
  specs.insert(specs.end(), share->processes.begin(), share->processes.end());
  profiles.insert(profiles.end(), share->profiles.begin(), share->profiles.end());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto& spec = specs[i];
    if (!profile_from_file) {
      vars["dds_profile"] = profiles[i];
    }
    auto command = launch::expand_command(spec, vars);
    if (!command) {
      return std::unexpected(command.error());
    }
    if (!fs::path(command->exec).is_absolute()) {
      command->exec = (service::executable_dir() / command->exec).string();
    }
    // Secured: every DDS process (one with --dds-profile or a security_role) gets its role's
    // identity.
    const bool dds_process =
        !spec.security_role.empty() || std::find(command->args.begin(), command->args.end(),
                                                 "--dds-profile") != command->args.end();
    if (!security.dir.empty() && dds_process) {
      const std::string role = role_of(spec);
      if (auto ok = check_role_files(root->string(), security, role, spec.where); !ok) {
        return std::unexpected(ok.error());
      }
      for (const std::string& arg :
           {std::string("--secure"), security.dir, std::string("--security-role"), role,
            std::string("--protection"), security.protection}) {
        command->args.push_back(arg);
      }
    }
    Child child;
    child.spec = spec;
    child.command = *command;
    child.log_path = self->logs_dir_ + "/" + spec.name + ".log";
    child.record.name = spec.name;
    child.record.exec = command->exec;
    child.record.args = command->args;
    self->children_.push_back(std::move(child));
  }
  return self;
}

Result<void> Launcher::write_generated() const {
  for (const auto& [path, text] : generated_) {
    std::error_code ec;
    fs::create_directories(fs::path(path).parent_path(), ec);
    if (auto ok = write_atomically(path, text); !ok) {
      return ok;
    }
  }
  return {};
}

Result<void> Launcher::check_executables() const {
  for (const auto& child : children_) {
    if (access(child.command.exec.c_str(), X_OK) != 0) {
      return fail(child.spec.where + ".exec: '" + child.command.exec +
                  "' does not exist or is not executable");
    }
  }
  return {};
}

void Launcher::print_plan(std::FILE* out) const {
  std::fprintf(out, "launch file: %s\nout: %s\n", launch_file_.c_str(), out_dir_.c_str());
  for (const auto& child : children_) {
    const bool found = access(child.command.exec.c_str(), X_OK) == 0;
    std::fprintf(out, "%s: %s%s\n", child.spec.name.c_str(), command_line(child.command).c_str(),
                 found ? "" : "   (executable missing)");
  }
}

int Launcher::run() {
  const std::int64_t start_ns = monotonic_ns();
  run_start_ns_ = start_ns;
  std::error_code ec;
  fs::create_directories(logs_dir_, ec);
  if (auto ok = write_generated(); !ok) {
    spdlog::error("{}", ok.error().message);
    return kExitChildFailed;
  }
  spdlog::info("{}: {} processes; logs in {}; wall-clock bound {}", launch_file_, children_.size(),
               logs_dir_,
               timeout_ns_ > 0 ? fmt::format("{:.1f} s", static_cast<double>(timeout_ns_) / 1e9)
                               : std::string("none"));
  if (options_.no_rt) {
    spdlog::info("--no-rt: CPU affinity and SCHED_FIFO priorities of the launch file ignored");
  } else if (lockstep_) {
    // Lock-step runs flat out: a SCHED_FIFO process that never sleeps starves every normal
    // one (measured: the recorder lost 84 % of the JointState samples).
    spdlog::info("lock-step run: SCHED_FIFO priorities of the launch file ignored");
  }
  for (auto& child : children_) {
    start(child, start_ns);
  }
  int forward_signal = SIGTERM;
  while (true) {
    const std::int64_t now_ns = monotonic_ns();
    reap(false, now_ns);
    if (!end_reason_.empty()) {
      break;  // the ends_run process finished, or failed for good
    }
    if (service::stop_requested()) {
      forward_signal = service::stop_signal() == SIGINT ? SIGINT : SIGTERM;
      end_reason_ = "stopped by " + signal_name(service::stop_signal());
      break;
    }
    if (timeout_ns_ > 0 && now_ns - start_ns >= timeout_ns_) {
      timed_out_ = true;
      end_reason_ =
          fmt::format("wall-clock bound of {:g} s reached", static_cast<double>(timeout_ns_) / 1e9);
      break;
    }
    for (auto& child : children_) {
      if (child.restart_at_ns && now_ns >= *child.restart_at_ns) {
        child.restart_at_ns.reset();
        ++child.record.restarts;
        start(child, now_ns);
      }
    }
    if (!any_running() && !any_pending_restart()) {
      end_reason_ = "every process exited";
      break;
    }
    std::this_thread::sleep_for(kPollInterval);
  }
  spdlog::info("run ends: {}", end_reason_);
  stop_all(forward_signal);
  return finish(start_ns);
}

void Launcher::start(Child& child, std::int64_t now_ns) {
  SpawnRequest request;
  request.name = child.spec.name;
  request.exec = child.command.exec;
  request.args = child.command.args;
  if (child.record.restarts > 0) {
    request.args.insert(request.args.end(), child.command.restart_args.begin(),
                        child.command.restart_args.end());
  }
  request.log_path = child.log_path;
  request.truncate_log = child.record.pids.empty();
  request.start_number = static_cast<int>(child.record.pids.size()) + 1;
  if (!options_.no_rt) {
    request.cpus = child.spec.cpus;
    request.priority = lockstep_ ? 0 : child.spec.priority;
  }
  auto spawned = spawn(request);
  if (!spawned) {
    spdlog::error("{}: {}", child.spec.name, spawned.error().message);
    add_failure(child.record, "could not start: " + spawned.error().message);
    return;
  }
  child.pid = spawned->pid;
  child.record.pids.push_back(spawned->pid);
  for (const auto& warning : spawned->warnings) {
    spdlog::warn("{}", warning);
  }
  if (!spawned->exec_error.empty()) {
    spdlog::error("{}: {}", child.spec.name, spawned->exec_error);
  }
  spdlog::info("started {} (pid {}{}) at {:.3f} s: {}", child.spec.name, child.pid,
               child.record.restarts > 0 ? ", restart " + std::to_string(child.record.restarts)
                                         : std::string(),
               static_cast<double>(now_ns - run_start_ns_) / 1e9, command_line(child.command));
}

void Launcher::reap(bool stopping, std::int64_t now_ns) {
  int status = 0;
  pid_t pid = 0;
  while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
    for (auto& child : children_) {
      if (child.pid == pid) {
        on_exit(child, status, stopping, now_ns);
        break;
      }
    }
  }
}

void Launcher::on_exit(Child& child, int status, bool stopping, std::int64_t now_ns) {
  launch::ProcessExit exit;
  exit.pid = child.pid;
  exit.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  exit.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  exit.during_stop = stopping;
  child.record.exits.push_back(exit);
  child.pid = -1;
  const std::string how = describe_status(status);
  const auto& name = child.spec.name;

  if (stopping) {
    const bool clean = (exit.signal == 0 && exit.exit_code == 0) ||
                       (exit.signal == stop_signal_sent_ && !child.killed_by_launcher);
    if (child.killed_by_launcher) {
      add_failure(child.record, fmt::format("did not stop within {:g} s of {}; killed",
                                            options_.stop_grace_s, signal_name(stop_signal_sent_)));
    } else if (!clean) {
      add_failure(child.record, how + " on " + signal_name(stop_signal_sent_));
    }
    if (clean) {
      spdlog::info("{} (pid {}) stopped: {}", name, exit.pid, how);
    } else {
      spdlog::error("{} (pid {}) did not stop cleanly: {}", name, exit.pid, how);
    }
    return;
  }
  if (exit.signal == 0 && exit.exit_code == 0) {
    spdlog::info("{} (pid {}) exited 0", name, exit.pid);
    if (child.spec.ends_run) {
      run_complete_ = true;
      end_reason_ = "complete: " + name + " exited 0";
    }
    return;
  }
  add_failure(child.record, how);
  spdlog::error("{} (pid {}) failed: {}; the other processes keep running", name, exit.pid, how);
  if (const auto delay_s = launch::restart_delay_s(child.spec.restart, child.record.restarts)) {
    child.restart_at_ns = now_ns + ns_from_s(*delay_s);
    spdlog::warn("restarting {} in {:.2f} s (restart {} of {})", name, *delay_s,
                 child.record.restarts + 1, child.spec.restart.max_restarts);
    return;
  }
  const bool never = child.spec.restart.mode == launch::RestartMode::kNever;
  spdlog::error(
      "{} is not restarted ({})", name,
      never ? std::string("restart: never")
            : "max_restarts " + std::to_string(child.spec.restart.max_restarts) + " used up");
  if (child.spec.ends_run) {
    end_reason_ = name + " (ends_run) failed: " + how;
  }
}

void Launcher::stop_all(int signal_number) {
  stop_signal_sent_ = signal_number;
  for (auto& child : children_) {
    child.restart_at_ns.reset();
  }
  for (const auto& child : children_) {
    if (child.pid > 0) {
      spdlog::info("sending {} to {} (pid {})", signal_name(signal_number), child.spec.name,
                   child.pid);
      ::kill(child.pid, signal_number);
    }
  }
  const auto wait_until = [this](std::int64_t deadline_ns) {
    while (any_running()) {
      const std::int64_t now_ns = monotonic_ns();
      reap(true, now_ns);
      if (!any_running() || now_ns >= deadline_ns) {
        break;
      }
      std::this_thread::sleep_for(kPollInterval);
    }
  };
  wait_until(monotonic_ns() + ns_from_s(options_.stop_grace_s));
  for (auto& child : children_) {
    if (child.pid > 0) {
      spdlog::error("{} (pid {}) did not stop within {} s of {}; sending SIGKILL", child.spec.name,
                    child.pid, options_.stop_grace_s, signal_name(signal_number));
      child.killed_by_launcher = true;
      ::kill(child.pid, SIGKILL);
    }
  }
  wait_until(monotonic_ns() + ns_from_s(kKillWait_s));
  for (const auto& child : children_) {
    if (child.pid > 0) {
      spdlog::error("{} (pid {}) is still not reaped after SIGKILL", child.spec.name, child.pid);
    }
  }
}

bool Launcher::any_running() const {
  for (const auto& child : children_) {
    if (child.pid > 0) {
      return true;
    }
  }
  return false;
}

bool Launcher::any_pending_restart() const {
  for (const auto& child : children_) {
    if (child.restart_at_ns) {
      return true;
    }
  }
  return false;
}

int Launcher::finish(std::int64_t start_ns) {
  launch::RunSummary summary;
  summary.launch_file = launch_file_;
  summary.out_dir = out_dir_;
  summary.end_reason = end_reason_;
  summary.wall_time_s = static_cast<double>(monotonic_ns() - start_ns) / 1e9;
  std::string failed;
  for (const auto& child : children_) {
    summary.processes.push_back(child.record);
    if (!child.record.failure.empty()) {
      const int restarts = child.record.restarts;
      failed += (failed.empty() ? "" : ", ") + child.spec.name + " (" + child.record.failure +
                (restarts > 0 ? "; restarted " + std::to_string(restarts) + " time" +
                                    (restarts == 1 ? "" : "s")
                              : std::string()) +
                ")";
    }
  }
  summary.exit_code = !failed.empty() ? kExitChildFailed : timed_out_ ? kExitTimeout : kExitOk;
  const std::string summary_path = out_dir_ + "/launch_summary.json";
  if (auto ok = write_atomically(summary_path, launch::to_json(summary)); !ok) {
    spdlog::error("{}", ok.error().message);
  }
  if (!failed.empty()) {
    spdlog::error("failed: {}", failed);
  }
  if (timed_out_) {
    spdlog::error("the run did not complete: {}", end_reason_);
  }
  spdlog::info("exit code {}; summary in {}", summary.exit_code, summary_path);
  return summary.exit_code;
}

}  // namespace mrac::launcher
