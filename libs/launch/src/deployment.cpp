#include <arpa/inet.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "deployment_parse.hpp"

namespace mrac::launch {
namespace {

using config::ConfigNode;

bool is_host_name(const std::string& name) {
  return !name.empty() && name.size() <= 32 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

Result<std::vector<std::string>> string_list(const ConfigNode& node, const std::string& key) {
  std::vector<std::string> out;
  const YAML::Node list = node.yaml()[key];
  if (!list || !list.IsSequence()) {
    return std::unexpected(node.error_at(key, "must be a list of process names"));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar()) {
      return std::unexpected(
          node.error_at(key + "[" + std::to_string(i) + "]", "must be a process name"));
    }
    out.push_back(list[i].Scalar());
  }
  return out;
}

Result<HostSpec> parse_host(const ConfigNode& node) {
  if (!node.is_map()) {
    return std::unexpected(node.error_at("", "must be a mapping with name, address, processes"));
  }
  if (auto ok = node.allow_only({"name", "address", "processes"}); !ok) {
    return std::unexpected(ok.error());
  }
  HostSpec host;
  host.where = node.file() + ": " + node.path();
  auto name = node.string("name");
  if (!name) {
    return std::unexpected(name.error());
  }
  if (!is_host_name(*name)) {
    return std::unexpected(
        node.error_at("name", "'" + *name + "' must be 1-32 letters, digits, '_' or '-'"));
  }
  host.name = *name;
  auto address = node.string("address");
  if (!address) {
    return std::unexpected(address.error());
  }
  if (auto ok = check_unicast_address(*address); !ok) {
    return std::unexpected(node.error_at("address", ok.error().message));
  }
  host.address = *address;
  auto processes = string_list(node, "processes");
  if (!processes) {
    return std::unexpected(processes.error());
  }
  host.processes = std::move(*processes);
  return host;
}

Result<void> parse_discovery(const ConfigNode& root, Deployment& deployment) {
  if (!root.has("discovery")) {
    return {};
  }
  auto node = root.child("discovery");
  if (!node) {
    return std::unexpected(node.error());
  }
  if (auto ok = node->allow_only({"mode", "servers"}); !ok) {
    return std::unexpected(ok.error());
  }
  auto mode = node->choice("mode", {"static", "server"});
  if (!mode) {
    return std::unexpected(mode.error());
  }
  if (*mode == "static") {
    if (node->has("servers")) {
      return std::unexpected(node->error_at("servers", "is only for mode: server"));
    }
    return {};
  }
  deployment.discovery = DiscoveryMode::kServer;
  auto servers = node->list("servers");
  if (!servers) {
    return std::unexpected(servers.error());
  }
  if (servers->empty() || servers->size() > 2) {
    return std::unexpected(
        node->error_at("servers", "must list the primary and at most one backup (1 or 2)"));
  }
  std::set<std::pair<std::string, std::int64_t>> seen;
  for (const auto& server : *servers) {
    if (auto ok = server.allow_only({"host", "port"}); !ok) {
      return std::unexpected(ok.error());
    }
    auto host = server.string("host");
    if (!host) {
      return std::unexpected(host.error());
    }
    if (find_host(deployment, *host) == nullptr) {
      return std::unexpected(server.error_at("host", "'" + *host + "' is not a host of the file"));
    }
    auto port = server.integer("port", 1024, 65535);
    if (!port) {
      return std::unexpected(port.error());
    }
    if (!seen.insert({*host, *port}).second) {
      return std::unexpected(server.error_at("port", "is already used by another server"));
    }
    deployment.servers.push_back({*host, static_cast<std::uint16_t>(*port)});
  }
  return {};
}

}  // namespace

Result<void> check_unicast_address(std::string_view address) {
  in_addr parsed{};
  const std::string text(address);
  if (inet_pton(AF_INET, text.c_str(), &parsed) != 1) {
    return fail("'" + text + "' is not a dotted-quad IPv4 address");
  }
  const std::uint32_t host_order = ntohl(parsed.s_addr);
  const std::uint32_t first = host_order >> 24U;
  if (host_order == 0 || host_order == 0xFFFFFFFFU || first == 127 ||
      (first >= 224 && first < 240)) {
    return fail("'" + text +
                "' is not a unicast address another host can reach (not 0.0.0.0, 127.x, "
                "multicast or broadcast)");
  }
  return {};
}

const HostSpec* find_host(const Deployment& deployment, std::string_view name) {
  for (const auto& host : deployment.hosts) {
    if (host.name == name) {
      return &host;
    }
  }
  return nullptr;
}

std::string host_address(const Deployment& deployment, std::string_view name) {
  const HostSpec* host = find_host(deployment, name);
  return host == nullptr ? std::string() : host->address;
}

std::string server_guid_prefix(std::size_t index) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string prefix = "44.53.";
  prefix += kHex[(index >> 4U) & 0xFU];
  prefix += kHex[index & 0xFU];
  return prefix + ".5f.45.50.52.4f.53.49.4d.41";
}

Result<std::optional<Deployment>> parse_deployment(const ConfigNode& root,
                                                   const std::vector<ProcessSpec>& processes) {
  if (!root.has("hosts")) {
    if (root.has("discovery")) {
      return std::unexpected(root.error_at("discovery", "needs a hosts list"));
    }
    return std::optional<Deployment>();
  }
  auto nodes = root.list("hosts");
  if (!nodes) {
    return std::unexpected(nodes.error());
  }
  if (nodes->empty()) {
    return std::unexpected(root.error_at("hosts", "must list at least one host"));
  }
  Deployment deployment;
  std::set<std::string> names;
  std::set<std::string> addresses;
  std::map<std::string, std::string> host_of_process;
  for (const auto& node : *nodes) {
    auto host = parse_host(node);
    if (!host) {
      return std::unexpected(host.error());
    }
    if (!names.insert(host->name).second) {
      return std::unexpected(
          node.error_at("name", "'" + host->name + "' is already used by another host"));
    }
    if (!addresses.insert(host->address).second) {
      return std::unexpected(
          node.error_at("address", "'" + host->address + "' is already used by another host"));
    }
    for (std::size_t i = 0; i < host->processes.size(); ++i) {
      const std::string& process = host->processes[i];
      const std::string key = "processes[" + std::to_string(i) + "]";
      const bool known = std::any_of(processes.begin(), processes.end(),
                                     [&](const ProcessSpec& p) { return p.name == process; });
      if (!known) {
        return std::unexpected(
            node.error_at(key, "'" + process + "' is not a process of the file"));
      }
      if (auto [at, inserted] = host_of_process.emplace(process, host->name); !inserted) {
        return std::unexpected(
            node.error_at(key, "'" + process + "' already runs on host '" + at->second + "'"));
      }
    }
    deployment.hosts.push_back(std::move(*host));
  }
  for (const auto& process : processes) {
    if (!host_of_process.contains(process.name)) {
      return std::unexpected(root.error_at(
          "hosts", "no host runs process '" + process.name + "' (" + process.where + ")"));
    }
  }
  if (auto ok = parse_discovery(root, deployment); !ok) {
    return std::unexpected(ok.error());
  }
  return std::optional<Deployment>(std::move(deployment));
}

}  // namespace mrac::launch
