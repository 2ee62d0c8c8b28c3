#include "mrac/launch/variables.hpp"

#include <cctype>

namespace mrac::launch {

bool is_variable_name(std::string_view name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())) != 0) {
    return false;
  }
  for (const char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') {
      return false;
    }
  }
  return true;
}

Result<std::string> substitute(std::string_view text, const Variables& variables) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] != '$' || i + 1 >= text.size() || text[i + 1] != '{') {
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    if (close == std::string_view::npos) {
      return fail("unclosed '${' in '" + std::string(text) + "'");
    }
    const std::string_view name = text.substr(i + 2, close - i - 2);
    const auto found = variables.find(name);
    if (found == variables.end()) {
      std::string known;
      for (const auto& [key, value] : variables) {
        known += (known.empty() ? "" : ", ") + key;
      }
      return fail("unknown variable '" + std::string(name) + "' in '" + std::string(text) +
                  "' (known: " + known + ")");
    }
    out += found->second;
    i = close + 1;
  }
  return out;
}

void derive_variables(Variables& variables, const std::vector<int>& standby_joints) {
  std::string standby;
  for (const int joint : standby_joints) {
    standby += (standby.empty() ? "--standby=" : ",") + std::to_string(joint);
  }
  variables["standby_flag"] = standby;
  const auto lockstep = variables.find("lockstep");
  if (lockstep != variables.end()) {
    variables["lockstep_flag"] = lockstep->second == "true" ? "--lockstep" : "";
  }
  // bus_log: true gives the gateway and the arm simulator a candump -L log each in ${out}.
  const auto bus_log = variables.find("bus_log");
  if (bus_log != variables.end()) {
    const bool on = bus_log->second == "true";
    const auto out = variables.find("out");
    const std::string dir = out == variables.end() ? std::string(".") : out->second;
    variables["bus_log_flag"] = on ? "--bus-log" : "";
    variables["gateway_bus_log"] = on ? dir + "/bus_gateway.log" : "";
    variables["arm_sim_bus_log"] = on ? dir + "/bus_arm_sim.log" : "";
  }
}

}  // namespace mrac::launch
