#pragma once
// Which field of each topic type is its own sequence (docs/topics.md, idl/*.idl) and the ids
// the gap count reads from a sample.
#include <type_traits>

#include "csv_file.hpp"
#include "gap_counter.hpp"
#include "mrac/dds/subscriber.hpp"
#include "mrac/dds/topics.hpp"

namespace mrac::recorder {

/// The CSV columns of `T`'s joint and sequence ("" where `T` has none). JointState's `seq` is
/// the gateway's cycle, per joint; SafetyState's `counter` increases by one per sample; the
/// other loop and status topics count their samples per writer in `writer_seq`. MotionRequest
/// and SafetyCommand have only the RTPS sequence number.
template <class T>
IdColumns id_columns() {
  IdColumns c;
  if constexpr (requires(const T& s) { s.joint_id(); }) {
    c.joint_id = "joint_id";
  }
  if constexpr (std::is_same_v<T, msg::JointState>) {
    c.sequence = "seq";
  } else if constexpr (std::is_same_v<T, msg::SafetyState>) {
    c.sequence = "counter";
  } else if constexpr (requires(const T& s) { s.writer_seq(); }) {
    c.sequence = "writer_seq";
  }
  return c;
}

template <class T>
SampleIds sample_ids(const T& s, std::uint64_t writer_id, std::int64_t writer_sequence,
                     std::int64_t receive_ns) {
  SampleIds ids;
  ids.writer_id = writer_id;
  ids.writer_sequence = writer_sequence;
  ids.receive_ns = receive_ns;
  if constexpr (requires { s.joint_id(); }) {
    ids.joint_id = s.joint_id();
  }
  if constexpr (std::is_same_v<T, msg::JointState>) {
    ids.has_sequence = true;
    ids.sequence = s.seq();
  } else if constexpr (std::is_same_v<T, msg::SafetyState>) {
    ids.has_sequence = true;
    ids.sequence = s.counter();
  } else if constexpr (requires { s.writer_seq(); }) {
    ids.has_sequence = true;
    ids.sequence = s.writer_seq();
  }
  return ids;
}

}  // namespace mrac::recorder
