#include "mrac/control/types.hpp"

#include <array>
#include <utility>

namespace mrac::control {
namespace {

constexpr std::array<std::pair<LawId, std::string_view>, 4> kLawNames{{
    {LawId::kPid, "pid"},
    {LawId::kTdeNtsm, "tde_ntsm"},
    {LawId::kMrac, "mrac"},
    {LawId::kMracDr, "mrac_dr"},
}};

}  // namespace

std::string_view law_name(LawId id) noexcept {
  for (const auto& [law, name] : kLawNames) {
    if (law == id) {
      return name;
    }
  }
  return "unknown";
}

std::optional<LawId> parse_law_id(std::string_view name) noexcept {
  for (const auto& [law, law_text] : kLawNames) {
    if (law_text == name) {
      return law;
    }
  }
  return std::nullopt;
}

}  // namespace mrac::control
