#include "random_arm.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "adaptation_variants.hpp"
#include "mrac/common/text.hpp"

namespace mrac::experiment {

ArmDraw draw_arm(std::uint64_t seed, int index) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32U),
                         static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(sequence);
  const auto log_uniform = [&](double low, double high) {
    return std::exp(std::uniform_real_distribution<double>(std::log(low), std::log(high))(rng));
  };
  ArmDraw draw;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    draw.link_mass_scale[j] = j == 0 ? 1.0 : log_uniform(0.5, 2.0);
    draw.link_inertia_scale[j] = log_uniform(0.5, 2.0);
    draw.friction_scale[j] = log_uniform(0.5, 3.0);
    draw.motor_gain_scale[j] = log_uniform(0.6, 1.5);
    draw.lag_scale[j] = log_uniform(0.5, 2.0);
    draw.dead_time_scale[j] = log_uniform(0.5, 2.0);
    draw.noise_deg[j] = std::uniform_real_distribution<double>(0.0, 0.1)(rng);
  }
  draw.payload_kg = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  draw.payload_step = index % 2 == 1;
  draw.noise_seed = rng();
  return draw;
}

sim::ArmModel apply_draw(const sim::ArmModel& base, const ArmDraw& draw) {
  sim::ArmModel arm = base;
  arm.turret_inertia_kg_m2 *= draw.link_inertia_scale[0];
  for (std::size_t l = 0; l < arm.links.size(); ++l) {
    sim::LinkParameters& link = arm.links[l];
    link.mass_kg *= draw.link_mass_scale[l + 1];
    link.inertia_x_kg_m2 *= draw.link_inertia_scale[l + 1];
    link.inertia_y_kg_m2 *= draw.link_inertia_scale[l + 1];
    link.inertia_z_kg_m2 *= draw.link_inertia_scale[l + 1];
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    sim::JointParameters& joint = arm.joints[j];
    joint.coulomb_friction_nm *= draw.friction_scale[j];
    joint.viscous_friction_nm_s_per_rad *= draw.friction_scale[j];
    joint.static_friction_nm *= draw.friction_scale[j];
    joint.torque_constant_nm_per_a *= draw.motor_gain_scale[j];
    joint.drive_time_constant_s *= draw.lag_scale[j];
    joint.drive_dead_time_s *= draw.dead_time_scale[j];
    joint.position_noise_deg = draw.noise_deg[j];
  }
  arm.payload_kg = draw.payload_kg;
  arm.seed = draw.noise_seed;
  return arm;
}

std::string draw_json(const ArmDraw& draw) {
  return "{\"link_mass_scale\": " + json_array(draw.link_mass_scale, 6) +
         ", \"link_inertia_scale\": " + json_array(draw.link_inertia_scale, 6) +
         ", \"friction_scale\": " + json_array(draw.friction_scale, 6) +
         ", \"motor_gain_scale\": " + json_array(draw.motor_gain_scale, 6) +
         ", \"lag_scale\": " + json_array(draw.lag_scale, 6) +
         ", \"dead_time_scale\": " + json_array(draw.dead_time_scale, 6) +
         ", \"noise_deg\": " + json_array(draw.noise_deg, 6) +
         ", \"payload_kg\": " + json_number(draw.payload_kg, 4) +
         ", \"payload_step\": " + (draw.payload_step ? "true" : "false") + "}";
}

}  // namespace mrac::experiment
