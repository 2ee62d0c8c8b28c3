#pragma once
/// The process's DDS participant, from the common options (profile, domain, name).
#include <memory>
#include <string>

#include "mrac/dds/participant.hpp"
#include "mrac/service/options.hpp"

namespace mrac::service {

/// The process and participant name of joint `joint_id`'s controller: "mrac-joint-2".
inline std::string joint_process_name(int joint_id) {
  return "mrac-joint-" + std::to_string(joint_id);
}

/// The participant name of joint `joint_id`'s standby controller: "mrac-joint-2-backup".
inline std::string joint_backup_process_name(int joint_id) {
  return joint_process_name(joint_id) + "-backup";
}

/// The DDS Security role of a participant name: "mrac-joint-2" -> "joint2", "mrac-joint-2-backup"
/// -> "joint2_backup", "mrac-record" -> "recorder", "mrac-ros2-bridge" -> "ros2_bridge",
/// "mrac-ipc-ping" -> "bench", "mrac-gateway" -> "gateway"; "" for a name of no service.
std::string security_role_of(const std::string& participant_name);

/// The participant, secured when `options.secure_dir` is set (docs/security.md): the role is
/// `--security-role` or security_role_of(participant_name); an error names a missing file.
Result<std::unique_ptr<dds::Participant>> make_participant(const CommonOptions& options,
                                                           const std::string& participant_name);

}  // namespace mrac::service
