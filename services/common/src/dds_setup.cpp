#include "mrac/service/dds_setup.hpp"

#include "mrac/service/paths.hpp"

namespace mrac::service {

std::string security_role_of(const std::string& participant_name) {
  const std::string prefix = "mrac-";
  if (!participant_name.starts_with(prefix)) {
    return "";
  }
  std::string rest = participant_name.substr(prefix.size());
  if (rest.starts_with("joint-")) {
    std::string role = "joint" + rest.substr(6);
    if (role.ends_with("-backup")) {
      role = role.substr(0, role.size() - 7) + "_backup";
    }
    return role;
  }
  if (rest == "record") {
    return "recorder";
  }
  if (rest.starts_with("ipc-")) {
    return "bench";
  }
  for (char& c : rest) {
    if (c == '-') {
      c = '_';
    }
  }
  return rest;
}

Result<std::unique_ptr<dds::Participant>> make_participant(const CommonOptions& options,
                                                           const std::string& participant_name) {
  auto paths = resolve_paths(options);
  if (!paths) {
    return std::unexpected(paths.error());
  }
  dds::ParticipantConfig config;
  config.profile_file = paths->dds_profile.string();
  config.domain_id = options.domain_id;
  config.name = participant_name;
  if (!options.secure_dir.empty()) {
    const std::string role =
        options.security_role.empty() ? security_role_of(participant_name) : options.security_role;
    if (role.empty()) {
      return fail("--secure: participant '" + participant_name +
                  "' has no DDS Security role of its own; give --security-role");
    }
    auto protection = dds::parse_protection(options.protection);
    if (!protection) {
      return prefix(protection.error(), "--protection");
    }
    auto files =
        dds::security_files(resolve(paths->root, options.secure_dir).string(), role, *protection);
    if (!files) {
      return std::unexpected(files.error());
    }
    config.security = std::move(*files);
  }
  return dds::Participant::create(std::move(config));
}

}  // namespace mrac::service
