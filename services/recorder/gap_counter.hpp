#pragma once
/// One topic's lost samples, per writer, from the sequence numbers of the samples recorded:
/// the writer's RTPS sequence number (1, 2, ... per DDS writer, for every topic) and, where
/// the topic has one, its own sequence field (JointState `seq` per joint, SafetyState
/// `counter`, `writer_seq`). A jump of n + 1 between two consecutive samples of a writer is a
/// gap of n samples. Pure: no I/O, no DDS.
#include <cstdint>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

namespace mrac::recorder {

/// What the gap count needs of one sample.
struct SampleIds {
  std::uint64_t writer_id = 0;
  std::uint64_t participant = 0;     ///< the writer's participant; 0: unknown (a restored row)
  std::int64_t writer_sequence = 0;  ///< RTPS sequence number
  std::uint32_t joint_id = 0;        ///< 0: the topic has none
  bool has_sequence = false;         ///< the topic has its own sequence field
  std::uint64_t sequence = 0;
  std::int64_t receive_ns = 0;
};

/// One run of consecutive missing samples.
struct Gap {
  std::uint64_t missing = 0;               ///< samples
  std::int64_t after_writer_sequence = 0;  ///< the last sample before the gap
  std::int64_t after_receive_ns = 0;       ///< its receive time
  std::int64_t span_ns = 0;                ///< receive time from it to the first after the gap
};

/// One writer's samples and gaps.
struct WriterGaps {
  std::uint64_t writer_id = 0;
  std::uint64_t participant = 0;  ///< of its latest live sample
  std::uint32_t joint_id = 0;     ///< of its first sample
  std::uint64_t samples = 0;      ///< recorded (duplicates excluded)
  std::int64_t first_writer_sequence = 0;
  std::int64_t last_writer_sequence = 0;
  std::int64_t first_receive_ns = 0;
  std::int64_t last_receive_ns = 0;
  std::uint64_t missing = 0;                 ///< RTPS sequence numbers skipped
  std::uint64_t gaps = 0;                    ///< runs of them
  std::uint64_t missing_across_restart = 0;  ///< part of `missing`: between two recorder runs
  Gap largest;
  std::uint64_t sequence_missing = 0;  ///< values of the topic's own sequence field skipped
  std::uint64_t duplicates = 0;        ///< at or below the last RTPS sequence number
  bool last_restored = false;          ///< the last sample came from an earlier recorder run
};

/// The sum over the writers of a topic (`largest`: the largest single gap).
struct GapTotals {
  std::uint64_t samples = 0;
  std::uint64_t missing = 0;
  std::uint64_t gaps = 0;
  std::uint64_t missing_across_restart = 0;
  Gap largest;
  std::uint64_t sequence_missing = 0;
  std::uint64_t duplicates = 0;
};

/// A writer that went silent: no sample for `silent_ns`. While its participant is alive its
/// samples since are lost with no later sample to show the gap (e.g. a transport that stopped
/// delivering); `estimated_missing` is that time at the writer's rate so far.
struct Silence {
  std::int64_t silent_ns = 0;
  std::uint64_t estimated_missing = 0;
};

/// `w` at `now_ns` (estimated_missing 0 with fewer than 2 samples or no time between them).
Silence silence_of(const WriterGaps& w, std::int64_t now_ns);

class GapCounter {
 public:
  enum class Verdict : std::uint8_t {
    kNew,        ///< record it
    kDuplicate,  ///< already recorded (e.g. a TRANSIENT_LOCAL sample again after a restart)
  };

  /// Counts `sample`, in the order received. `restored`: a row read back from the file an
  /// earlier recorder run wrote (the gap to the next live sample is counted as across the
  /// restart). A writer's first sample is a baseline: what it wrote before is not counted.
  Verdict observe(const SampleIds& sample, bool restored = false);

  /// Whether `sample`'s writer was already counted at or past its sequence number: the same
  /// sample through the other reader of a topic that has two (observe() would call it a
  /// duplicate).
  bool seen(const SampleIds& sample) const;

  /// Sets the participant of a writer known from restored rows (which do not carry it).
  void set_participant(std::uint64_t writer_id, std::uint64_t participant);

  /// In the order first seen.
  const std::vector<WriterGaps>& writers() const { return writers_; }
  GapTotals totals() const;

 private:
  std::vector<WriterGaps> writers_;
  std::unordered_map<std::uint64_t, std::size_t> index_;  // writer_id -> writers_
  std::map<std::pair<std::uint64_t, std::uint32_t>, std::uint64_t> last_sequence_;
};

}  // namespace mrac::recorder
