#pragma once
// Parsing of the launch file's `hosts` and `discovery` (launch_file.cpp calls it).
#include <optional>
#include <vector>

#include "mrac/config/config_node.hpp"
#include "mrac/launch/deployment.hpp"
#include "mrac/launch/launch_file.hpp"

namespace mrac::launch {

/// nullopt when the file has no `hosts` (a single-host launch file); else the checked hosts:
/// unique names and addresses, every process on exactly one host, and the discovery servers
/// on hosts of the file.
Result<std::optional<Deployment>> parse_deployment(const config::ConfigNode& root,
                                                   const std::vector<ProcessSpec>& processes);

}  // namespace mrac::launch
