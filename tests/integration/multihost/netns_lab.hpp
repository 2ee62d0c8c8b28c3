#pragma once
/// Namespace "hosts" for a test (netns.sh does the work): hosts <prefix>-h1..hN on 10.77.14.1..N,
/// each joined by a veth pair to a bridge in <prefix>-br. The prefix is "mh<pid>", so that the
/// leftovers of a crashed run are removed by the next one (NetnsLab::create runs `netns.sh
/// stale` first). The destructor removes every namespace of the prefix, killing what runs there.
#include <optional>
#include <string>
#include <vector>

namespace mrac::test {

inline constexpr const char* kLabSubnet = "10.77.14";  ///< exists only inside the namespaces

class NetnsLab {
 public:
  /// nullopt, with `why` set, when namespaces cannot be made (no CAP_NET_ADMIN) or netns.sh failed.
  static std::optional<NetnsLab> create(int hosts, std::string& why);
  ~NetnsLab();
  NetnsLab(NetnsLab&& other) noexcept;
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;
  NetnsLab& operator=(NetnsLab&&) = delete;

  /// Host `index` (1-based): its namespace name and address.
  std::string ns(int index) const;
  std::string address(int index) const;
  /// `argv` run inside host `index` (`ip netns exec <ns> argv...`; exec, no extra process).
  std::vector<std::string> in_host(int index, const std::vector<std::string>& argv) const;
  /// The cable of host `index`: its bridge-side veth up or down. True on success.
  bool set_link(int index, bool up) const;
  /// Namespaces named with this run's prefix that exist now.
  std::vector<std::string> namespaces() const;

 private:
  explicit NetnsLab(std::string prefix) : prefix_(std::move(prefix)) {}
  std::string prefix_;
};

/// The namespaces of every "mh*" prefix (for the leak check).
std::vector<std::string> lab_namespaces(const std::string& prefix);

}  // namespace mrac::test

namespace mrac::test {

/// Processes still running from this build (a cmdline naming build/bin or build/test-out),
/// other than this test and its parent: "pid cmdline" lines, empty when none.
std::string leftover_processes();

}  // namespace mrac::test
