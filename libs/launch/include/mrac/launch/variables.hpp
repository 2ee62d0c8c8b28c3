#pragma once
/// Launch variables and `${name}` substitution. Set-up code only.
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mrac/common/error.hpp"

namespace mrac::launch {

/// Variable name -> value, e.g. {"law", "mrac"}. Booleans are "true"/"false".
using Variables = std::map<std::string, std::string, std::less<>>;

/// True for a name made of [A-Za-z_][A-Za-z0-9_]*.
bool is_variable_name(std::string_view name);

/// Replaces every `${name}` in `text` by its value. A `$` not followed by `{` is literal.
/// Errors: an unknown variable (listing the known ones) or an unclosed `${`.
Result<std::string> substitute(std::string_view text, const Variables& variables);

/// Sets `lockstep_flag` to "--lockstep" when `lockstep` is "true", else to "" (only when
/// `lockstep` is defined), so that an argument `${lockstep_flag}` can vanish. Likewise, when
/// `bus_log` is defined: `bus_log_flag` "--bus-log" and `gateway_bus_log` / `arm_sim_bus_log`
/// the files `${out}/bus_gateway.log` / `${out}/bus_arm_sim.log` when it is "true", else "".
/// And `standby_flag` to "--standby=2,3" for the joints with a standby controller, or "".
void derive_variables(Variables& variables, const std::vector<int>& standby_joints = {});

}  // namespace mrac::launch
