#pragma once
// Every field of every topic type, in IDL order, for the CSV header and rows. Keep in step
// with idl/*.idl: a field missing here is a column missing from the recording.
#include <array>
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "mrac/dds/topics.hpp"

namespace mrac::recorder {

// `visit(name, value)` for each field of `s`. Arrays and nested structs are handled by the
// visitors below (name_0..name_3, drives_0_statusword, ...).
#define MRAC_FIELD(name) visit(#name, s.name())

template <class Visitor>
void visit_fields(const msg::JointState& s, Visitor& visit) {
  MRAC_FIELD(joint_id);
  MRAC_FIELD(seq);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(sync_stamp_ns);
  MRAC_FIELD(position_rad);
  MRAC_FIELD(velocity_rad_s);
  MRAC_FIELD(applied_voltage_v);
  MRAC_FIELD(current_a);
  MRAC_FIELD(position_counts);
  MRAC_FIELD(velocity_counts_s);
  MRAC_FIELD(statusword);
  MRAC_FIELD(drive_state);
  MRAC_FIELD(flags);
}

template <class Visitor>
void visit_fields(const msg::JointCommand& s, Visitor& visit) {
  MRAC_FIELD(joint_id);
  MRAC_FIELD(seq);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(state_received_ns);
  MRAC_FIELD(writer_seq);
  MRAC_FIELD(voltage_v);
  MRAC_FIELD(law_id);
  MRAC_FIELD(reserved);
  MRAC_FIELD(status_bits);
}

template <class Visitor>
void visit_fields(const msg::JointSetpoint& s, Visitor& visit) {
  MRAC_FIELD(joint_id);
  MRAC_FIELD(seq);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(writer_seq);
  MRAC_FIELD(position_rad);
  MRAC_FIELD(velocity_rad_s);
  MRAC_FIELD(acceleration_rad_s2);
  MRAC_FIELD(mode);
  MRAC_FIELD(reserved);
  MRAC_FIELD(flags);
}

template <class Visitor>
void visit_fields(const msg::ControllerStatus& s, Visitor& visit) {
  MRAC_FIELD(joint_id);
  MRAC_FIELD(seq);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(writer_seq);
  MRAC_FIELD(law_id);
  MRAC_FIELD(reserved);
  MRAC_FIELD(status_bits);
  MRAC_FIELD(k1);
  MRAC_FIELD(k2);
  MRAC_FIELD(phi);
  MRAC_FIELD(disturbance_estimate_v);
  MRAC_FIELD(reference_position_rad);
  MRAC_FIELD(reference_velocity_rad_s);
  MRAC_FIELD(setpoint_position_rad);
  MRAC_FIELD(tracking_error_rad);
  MRAC_FIELD(voltage_v);
  MRAC_FIELD(step_time_ns);
  MRAC_FIELD(step_time_max_ns);
  MRAC_FIELD(sample_path_time_max_ns);
  MRAC_FIELD(commands_sent);
  MRAC_FIELD(rejected_states);
  MRAC_FIELD(rejected_setpoints);
  MRAC_FIELD(missing_setpoints);
  MRAC_FIELD(deadline_missed_raw);
  MRAC_FIELD(deadline_missed_events);
}

template <class Visitor>
void visit_fields(const msg::SafetyState& s, Visitor& visit) {
  MRAC_FIELD(counter);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(state);
  MRAC_FIELD(stop_category);
  MRAC_FIELD(offending_joint);
  MRAC_FIELD(reserved);
  MRAC_FIELD(reason_code);
  MRAC_FIELD(reason_text);
}

template <class Visitor>
void visit_fields(const msg::MotionRequest& s, Visitor& visit) {
  MRAC_FIELD(request_id);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(kind);
  MRAC_FIELD(reserved);
  MRAC_FIELD(goal_position_rad);
  MRAC_FIELD(sine_amplitude_rad);
  MRAC_FIELD(sine_phase_rad);
  MRAC_FIELD(sine_period_s);
  MRAC_FIELD(duration_s);
  MRAC_FIELD(velocity_scale);
}

template <class Visitor>
void visit_fields(const msg::MotionResult& s, Visitor& visit) {
  MRAC_FIELD(request_id);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(status);
  MRAC_FIELD(request_kind);
  MRAC_FIELD(reserved);
  MRAC_FIELD(duration_s);
  MRAC_FIELD(reason);
}

template <class Visitor>
void visit_fields(const msg::SafetyCommand& s, Visitor& visit) {
  MRAC_FIELD(request_id);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(command);
  MRAC_FIELD(stop_category);
  MRAC_FIELD(source);
}

template <class Visitor>
void visit_fields(const msg::DriveStatus& s, Visitor& visit) {
  MRAC_FIELD(joint_id);
  MRAC_FIELD(drive_state);
  MRAC_FIELD(nmt_state);
  MRAC_FIELD(statusword);
  MRAC_FIELD(last_emcy_code);
  MRAC_FIELD(active_controller);
  MRAC_FIELD(reserved);
  MRAC_FIELD(heartbeat_age_ns);
  MRAC_FIELD(tpdo_gaps);
  MRAC_FIELD(late_commands);
  MRAC_FIELD(substituted_commands);
  MRAC_FIELD(rejected_commands);
  MRAC_FIELD(foreign_commands);
  MRAC_FIELD(controller_switches);
  MRAC_FIELD(last_switch_ns);
}

template <class Visitor>
void visit_fields(const msg::GatewayStatus& s, Visitor& visit) {
  MRAC_FIELD(seq);
  MRAC_FIELD(stamp_ns);
  MRAC_FIELD(writer_seq);
  MRAC_FIELD(drives);
  MRAC_FIELD(frames_sent);
  MRAC_FIELD(frames_received);
  MRAC_FIELD(malformed_datagrams);
  MRAC_FIELD(invalid_frames);
  MRAC_FIELD(unknown_frames);
  MRAC_FIELD(cycles);
  MRAC_FIELD(missed_cycles);
  MRAC_FIELD(cycle_time_max_ns);
  MRAC_FIELD(jitter_max_ns);
  MRAC_FIELD(safety_input_state);
  MRAC_FIELD(stopping);
  MRAC_FIELD(latched);
  MRAC_FIELD(fault_joint);
  MRAC_FIELD(fault_reason);
  MRAC_FIELD(foreign_datagrams);
  MRAC_FIELD(foreign_safety_samples);
  MRAC_FIELD(parameter_reads);
  MRAC_FIELD(parameter_rounds);
}

#undef MRAC_FIELD

template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};

template <class T>
concept FixedString = requires(const T& t) {
  t.to_string();
};

/// Collects the column names: arrays as name_0.., nested structs as name_i_field.
class HeaderVisitor {
 public:
  explicit HeaderVisitor(std::string& line, std::string prefix = "")
      : line_(line), prefix_(std::move(prefix)) {}

  template <class V>
  void operator()(std::string_view name, const V& value) {
    if constexpr (IsStdArray<V>::value) {
      for (std::size_t i = 0; i < value.size(); ++i) {
        (*this)(std::string(name) + "_" + std::to_string(i), value[i]);
      }
    } else if constexpr (std::is_arithmetic_v<V> || FixedString<V>) {
      line_ += ',';
      line_ += prefix_;
      line_ += name;
    } else {
      HeaderVisitor nested(line_, prefix_ + std::string(name) + "_");
      visit_fields(value, nested);
    }
  }

 private:
  std::string& line_;
  std::string prefix_;
};

/// Appends the values, comma-separated, in the header's order. Doubles are written in the
/// shortest form that reads back to the same value.
class RowVisitor {
 public:
  explicit RowVisitor(std::string& line) : line_(line) {}

  template <class V>
  void operator()(std::string_view, const V& value) {
    if constexpr (IsStdArray<V>::value) {
      for (const auto& element : value) {
        (*this)("", element);
      }
    } else if constexpr (std::is_arithmetic_v<V>) {
      char buffer[32];
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
      line_ += ',';
      line_.append(buffer, result.ptr);
    } else if constexpr (FixedString<V>) {
      line_ += ",\"";
      for (const char c : std::string_view(value.c_str())) {
        line_ += c;
        if (c == '"') {
          line_ += '"';
        }
      }
      line_ += '"';
    } else {
      visit_fields(value, *this);
    }
  }

 private:
  std::string& line_;
};

}  // namespace mrac::recorder
