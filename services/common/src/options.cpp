#include "mrac/service/options.hpp"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "mrac/common/logging.hpp"
#include "mrac/common/version.hpp"
#include "mrac/service/paths.hpp"

namespace mrac::service {

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_option("--root", options.root, "Repository root (default: found from the executable)");
  app.add_option("--domain", options.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-profile", options.dds_profile,
                 "Fast DDS XML profile (default: deploy/dds/loopback.xml)");
  app.add_option("--log-file", options.log_file, "Also log to this file");
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  auto* secure = app.add_option("--secure", options.secure_dir,
                                "DDS Security: the make-pki folder (docs/security.md)");
  app.add_option("--security-role", options.security_role,
                 "DDS Security role (default: from the participant name, e.g. joint2)")
      ->needs(secure);
  app.add_option("--protection", options.protection,
                 "DDS Security rtps_protection_kind: NONE, SIGN, ENCRYPT")
      ->check(CLI::IsMember({"NONE", "SIGN", "ENCRYPT"}, CLI::ignore_case))
      ->needs(secure);
}

void prepare_cli(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", program + " " + std::string(build_version()),
                       "Print the build's version (git describe) and exit");
  // A usage error names the program (mrac-move: --goal: ...), then exits 2.
  app.failure_message([program](const CLI::App* failed, const CLI::Error& e) {
    return program + ": " + CLI::FailureMessage::simple(failed, e);
  });
  // --help names what a text option holds, for the options every tool shares.
  static constexpr std::pair<const char*, const char*> kKinds[] = {
      {"--root", "DIR"},           {"--out", "DIR"},          {"--secure", "DIR"},
      {"--security-role", "ROLE"}, {"--dds-profile", "FILE"}, {"--log-file", "FILE"},
      {"--robot", "FILE"},         {"--control", "FILE"},     {"--json", "FILE"},
      {"--stats-json", "FILE"},    {"--bus-log", "FILE"},     {"--bus", "URI"},
      {"--log-level", "LEVEL"}};
  for (CLI::Option* option : app.get_options()) {
    for (const auto& [name, kind] : kKinds) {
      if (option->get_name() == name && option->get_type_name().starts_with("TEXT")) {
        option->type_name(kind);
      }
    }
  }
  // --help shows every option's default: the value bound before parsing.
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size() != 0 && option->get_default_str().empty()) {
      option->capture_default_str();
      if (option->get_default_str() == "[]") {
        option->default_str("");  // an empty list has no default worth showing
      }
    }
  }
}

int parse_cli(CLI::App& app, int argc, char** argv) {
  const std::string program =
      argc > 0 && argv[0] != nullptr ? std::filesystem::path(argv[0]).filename().string() : "mrac";
  prepare_cli(app, program);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return -1;
}

int parse_cli(CLI::App& app, int argc, char** argv, std::initializer_list<OptionAlias> aliases) {
  std::vector<std::string> words(argv, argv + argc);
  for (auto& word : words) {
    for (const auto& alias : aliases) {
      const std::string old_name = alias.old_name;
      if (word == old_name) {
        word = alias.new_name;
      } else if (word.starts_with(old_name + "=")) {
        word = alias.new_name + word.substr(old_name.size());
      }
    }
  }
  std::vector<char*> rewritten;
  for (auto& word : words) {
    rewritten.push_back(word.data());
  }
  rewritten.push_back(nullptr);
  return parse_cli(app, argc, rewritten.data());
}

Result<ResolvedPaths> resolve_paths(const CommonOptions& options) {
  auto root = project_root(options.root);
  if (!root) {
    return std::unexpected(root.error());
  }
  return ResolvedPaths{*root, resolve(*root, options.dds_profile)};
}

int init_logging(const std::string& process_name, const CommonOptions& options) {
  if (auto ok = setup_logging(process_name, options.log_file, options.log_level); !ok) {
    std::fprintf(stderr, "%s: %s\n", process_name.c_str(), ok.error().message.c_str());
    return 1;
  }
  return -1;
}

}  // namespace mrac::service
