#include "mrac/service/dds_setup.hpp"

namespace mrac::service {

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
  return dds::Participant::create(std::move(config));
}

}  // namespace mrac::service
