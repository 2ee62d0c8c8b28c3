#pragma once
/// Command-line options every service shares: --root, --domain, --dds-profile, --log-file,
/// --log-level, and DDS Security's --secure, --security-role, --protection (docs/security.md).
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>

#include <CLI/CLI.hpp>

#include "mrac/common/error.hpp"

namespace mrac::service {

inline constexpr const char* kDefaultDdsProfile = "deploy/dds/loopback.xml";

struct CommonOptions {
  std::string root;                              ///< repository root ("" = from the executable)
  std::uint32_t domain_id = 0;                   ///< DDS domain
  std::string dds_profile = kDefaultDdsProfile;  ///< relative paths resolve against the root
  std::string log_file;                          ///< "" = stderr only
  std::string log_level = "info";
  std::string secure_dir;           ///< make-pki folder; "" = no DDS Security
  std::string security_role;        ///< "" = from the participant name (security_role_of())
  std::string protection = "SIGN";  ///< the governance's rtps_protection_kind
};

void add_common_options(CLI::App& app, CommonOptions& options);

/// Parses argv; prints help, the version or a clear error. Returns the exit code to use when
/// main must return now (--help, --version: 0; a usage error: 2, the message naming the
/// program), or -1 to go on. Runtime failures after it are exit 1 (docs/operations.md).
int parse_cli(CLI::App& app, int argc, char** argv);

/// An option's old spelling, kept for one release and hidden from --help: `--wait 5` and
/// `--wait=5` are read as `--wait-s`.
struct OptionAlias {
  const char* old_name;
  const char* new_name;
};

/// parse_cli() that first rewrites each alias in argv to its new name.
int parse_cli(CLI::App& app, int argc, char** argv, std::initializer_list<OptionAlias> aliases);

/// What parse_cli() adds before parsing, for a tool that parses by itself: `--version`
/// (`program` and the git describe), usage errors prefixed with `program`, defaults in --help.
void prepare_cli(CLI::App& app, const std::string& program);

/// The root folder and the absolute DDS profile path.
struct ResolvedPaths {
  std::filesystem::path root;
  std::filesystem::path dds_profile;
};
Result<ResolvedPaths> resolve_paths(const CommonOptions& options);

/// Sets up logging for `process_name`; returns the exit code on error (1) or -1.
int init_logging(const std::string& process_name, const CommonOptions& options);

}  // namespace mrac::service
