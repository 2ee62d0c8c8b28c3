#include "commission_output.hpp"

#include <algorithm>
#include <cstdio>
#include <regex>
#include <sstream>
#include <vector>

#include "mrac/common/text.hpp"
#include "mrac/experiment/commissioning.hpp"

namespace mrac::commission {
namespace {

std::size_t indent_of(const std::string& line) {
  const auto first = line.find_first_not_of(' ');
  return first == std::string::npos ? line.size() : first;
}

bool is_content(const std::string& line) {
  const auto first = line.find_first_not_of(' ');
  return first != std::string::npos && line[first] != '#';
}

}  // namespace

Result<std::string> commissioned_control_yaml(
    const std::string& base, std::span<const ident::JointModel> models,
    std::span<const control::ReferenceModelParams> references, StderrKeys stderr_keys,
    const std::string& note) {
  std::vector<std::string> lines;
  std::istringstream in(base);
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  const std::regex key_line(
      R"(^(\s*(?:- )?)(nominal_gain_deg_s2_per_v|nominal_damping_per_s|nominal_gravity_stiffness_per_s2|nominal_gain_stderr_deg_s2_per_v|nominal_damping_stderr_per_s):\s*([^#]*?)\s*(#.*)?$)");
  const std::regex box_line(
      R"(^(\s*)(k1_v_per_deg|k2_v_s_per_deg|phi_v_per_deg):\s*\[[^\]]*\]\s*(#.*)?$)");
  const auto model_of = [&](int joint_id) -> const ident::JointModel* {
    for (const ident::JointModel& m : models) {
      if (m.joint_id == joint_id) {
        return &m;
      }
    }
    return nullptr;
  };

  std::ostringstream out;
  out << "# Commissioned by mrac-commission (docs/commissioning.md): " << note << "\n"
      << "# Every joint's nominal model (nominal_* here and under mrac_dr:) is the identified "
         "one;\n"
      << "# the rest is the base control YAML.\n";
  int joint_id = 0;
  bool in_joints = false;
  std::size_t joints_indent = 0;
  std::size_t mrac_dr_indent = std::string::npos;
  for (const std::string& line : lines) {
    if (is_content(line)) {
      const std::size_t indent = indent_of(line);
      if (mrac_dr_indent != std::string::npos && indent <= mrac_dr_indent) {
        mrac_dr_indent = std::string::npos;
      }
      if (line.compare(indent, 7, "joints:") == 0) {
        in_joints = true;
        joints_indent = indent;
      } else if (in_joints && indent <= joints_indent && line.compare(indent, 2, "- ") != 0) {
        in_joints = false;
      }
      if (in_joints && line.compare(indent, 2, "- ") == 0 && indent <= joints_indent + 2) {
        ++joint_id;
      }
      if (in_joints && line.compare(indent, 8, "mrac_dr:") == 0) {
        mrac_dr_indent = indent;
      }
    }
    std::smatch match;
    const ident::JointModel* model = in_joints ? model_of(joint_id) : nullptr;
    if (model != nullptr && mrac_dr_indent != std::string::npos &&
        static_cast<std::size_t>(joint_id) <= references.size() &&
        std::regex_match(line, match, box_line)) {
      const ident::JointModelEstimate& m = model->model;
      const control::GainBounds box = experiment::projection_around(
          {.gain_deg_s2_per_v = m.gain_deg_s2_per_v.value,
           .damping_per_s = m.damping_per_s.value,
           .gravity_stiffness_per_s2 = m.gravity_stiffness_per_s2.value},
          references[static_cast<std::size_t>(joint_id - 1)]);
      const std::string key = match[2];
      const auto pick = [&](const control::AdaptiveGains& g) {
        return key == "k1_v_per_deg"     ? g.k1_v_per_deg
               : key == "k2_v_s_per_deg" ? g.k2_v_s_per_deg
                                         : g.phi_v_per_deg;
      };
      const double lo = pick(box.min);
      const double hi = pick(box.max);
      out << match[1] << key << ": [" << number_text(lo, 6) << ", " << number_text(hi, 6)
          << "]    # recentred on the commissioned model\n";
      continue;
    }
    if (model == nullptr || !std::regex_match(line, match, key_line)) {
      out << line << "\n";
      continue;
    }
    const std::string key = match[2];
    const bool under_mrac_dr = mrac_dr_indent != std::string::npos;
    if (key.find("stderr") != std::string::npos) {
      continue;  // written again below, from this commissioning
    }
    const ident::JointModelEstimate& m = model->model;
    const ident::Estimate& value = key == "nominal_gain_deg_s2_per_v" ? m.gain_deg_s2_per_v
                                   : key == "nominal_damping_per_s"   ? m.damping_per_s
                                                                      : m.gravity_stiffness_per_s2;
    out << match[1] << key << ": " << number_text(value.value, 6) << "    # commissioned, stderr "
        << number_text(value.standard_error, 6) << "\n";
    if (under_mrac_dr && stderr_keys == StderrKeys::kAsKeys &&
        key != "nominal_gravity_stiffness_per_s2") {
      const std::string pad(match[1].str().size(), ' ');
      const bool gain = key == "nominal_gain_deg_s2_per_v";
      out << pad << (gain ? "nominal_gain_stderr_deg_s2_per_v: " : "nominal_damping_stderr_per_s: ")
          << number_text(gain ? m.gain_deg_s2_per_v.standard_error : m.damping_per_s.standard_error,
                         6)
          << "\n";
    }
  }
  for (const ident::JointModel& m : models) {
    if (m.joint_id < 1 || m.joint_id > joint_id) {
      return fail("joint " + std::to_string(m.joint_id) + " was commissioned, but the base " +
                  "control YAML has " + std::to_string(joint_id) + " joints");
    }
  }
  return out.str();
}

std::string commission_json(std::span<const ident::JointModel> models) {
  std::ostringstream out;
  out << "{\"joints\": [";
  for (std::size_t i = 0; i < models.size(); ++i) {
    const ident::JointModel& j = models[i];
    const ident::JointModelEstimate& m = j.model;
    const ident::ExcitationBounds& b = j.excitation_params.bounds;
    out << (i == 0 ? "\n" : ",\n") << "  {\"id\": " << j.joint_id
        << ", \"gain_deg_s2_per_v\": " << number_text(m.gain_deg_s2_per_v.value, 6)
        << ", \"gain_stderr\": " << number_text(m.gain_deg_s2_per_v.standard_error, 6)
        << ", \"damping_per_s\": " << number_text(m.damping_per_s.value, 6)
        << ", \"damping_stderr\": " << number_text(m.damping_per_s.standard_error, 6)
        << ", \"gravity_stiffness_per_s2\": " << number_text(m.gravity_stiffness_per_s2.value, 6)
        << ", \"gravity_stiffness_stderr\": "
        << number_text(m.gravity_stiffness_per_s2.standard_error, 6)
        << ", \"gravity_offset_v\": " << number_text(m.gravity_offset_v.value, 6)
        << ", \"gravity_offset_stderr\": " << number_text(m.gravity_offset_v.standard_error, 6)
        << ", \"coulomb_v\": " << number_text(m.coulomb_v.value, 6)
        << ", \"coulomb_stderr\": " << number_text(m.coulomb_v.standard_error, 6)
        << ", \"dead_time_s\": " << number_text(m.dead_time_s.value, 6)
        << ", \"dead_time_stderr\": " << number_text(m.dead_time_s.standard_error, 6)
        << ", \"residual_rms_deg\": " << number_text(m.residual_rms_deg, 6)
        << ", \"samples\": " << m.samples
        << ",\n   \"excitation\": {\"voltage_limit_v\": " << number_text(b.voltage_limit_v, 6)
        << ", \"position_window_deg\": " << number_text(b.position_window_deg, 6)
        << ", \"max_velocity_deg_s\": " << number_text(b.max_velocity_deg_s, 6)
        << ", \"duration_s\": " << number_text(j.excitation_params.duration_s, 6)
        << ", \"start_position_deg\": " << number_text(j.excitation.start_position_deg, 6)
        << ", \"final_amplitude_v\": " << number_text(j.excitation.final_amplitude_v, 6)
        << ", \"peak_voltage_v\": " << number_text(j.excitation.peak_voltage_v, 6)
        << ", \"peak_excursion_deg\": " << number_text(j.excitation.peak_excursion_deg, 6)
        << ", \"peak_velocity_deg_s\": " << number_text(j.excitation.peak_velocity_deg_s, 6)
        << "}}";
  }
  out << "\n]}\n";
  return out.str();
}

std::string commission_table(std::span<const ident::JointModel> models) {
  std::ostringstream out;
  out << "joint  K [deg/s^2/V]        a [1/s]        g_s [1/s^2]     u_g [V]   Coulomb [V]  "
         "dead time [ms]  peak |dq| [deg] |v| [deg/s]\n";
  for (const ident::JointModel& j : models) {
    const ident::JointModelEstimate& m = j.model;
    char line[256];
    std::snprintf(line, sizeof line,
                  "%5d  %8.1f +- %-7.1f  %6.2f +- %-5.2f  %6.1f +- %-5.1f  %7.3f   %6.3f      "
                  "%5.1f +- %-4.1f   %6.2f          %6.1f\n",
                  j.joint_id, m.gain_deg_s2_per_v.value, m.gain_deg_s2_per_v.standard_error,
                  m.damping_per_s.value, m.damping_per_s.standard_error,
                  m.gravity_stiffness_per_s2.value, m.gravity_stiffness_per_s2.standard_error,
                  m.gravity_offset_v.value, m.coulomb_v.value, 1e3 * m.dead_time_s.value,
                  1e3 * m.dead_time_s.standard_error, j.excitation.peak_excursion_deg,
                  j.excitation.peak_velocity_deg_s);
    out << line;
  }
  return out.str();
}

}  // namespace mrac::commission
