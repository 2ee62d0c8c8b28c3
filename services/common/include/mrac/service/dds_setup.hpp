#pragma once
/// The process's DDS participant, from the common options (profile, domain, name).
#include <memory>
#include <string>

#include "mrac/dds/participant.hpp"
#include "mrac/service/options.hpp"

namespace mrac::service {

Result<std::unique_ptr<dds::Participant>> make_participant(const CommonOptions& options,
                                                           const std::string& participant_name);

}  // namespace mrac::service
