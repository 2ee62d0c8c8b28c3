#pragma once
/// `<out>/summary.json`: what the recording holds and what it misses, per topic and per
/// writer, rewritten (atomically) after every flush. It also names the process that started
/// the recorder, so that a restart by the same parent (the launcher) appends to the recording
/// instead of starting a new one.
#include <sys/types.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gap_counter.hpp"
#include "mrac/common/error.hpp"

namespace mrac::recorder {

/// The recorder's parent process: its PID and start time (/proc/<pid>/stat field 22, clock
/// ticks since boot), which together survive no PID reuse.
struct ParentIdentity {
  std::int64_t pid = 0;
  std::uint64_t start_ticks = 0;
  bool operator==(const ParentIdentity&) const = default;
};

/// This process's parent (start_ticks 0 when /proc is unreadable).
ParentIdentity parent_identity();

/// A writer silent this long while its participant is alive is reported as losing samples.
inline constexpr std::int64_t kSilentWhileAliveNs = 1'000'000'000;

/// One writer in the summary: its gaps, and whether it went silent while alive.
struct WriterReport {
  WriterGaps gaps;
  bool participant_alive = false;   ///< its participant is still discovered
  Silence silence;                  ///< at the summary's time
  bool silent_while_alive = false;  ///< alive and silent for more than kSilentWhileAliveNs
};

WriterReport report_writer(const WriterGaps& gaps, bool participant_alive, std::int64_t now_ns);

struct TopicSummary {
  std::string topic;
  std::string sequence_field;  ///< "" when only the RTPS sequence number is checked
  std::uint64_t recorded = 0;  ///< rows in the file
  GapTotals gaps;
  std::uint64_t dds_lost = 0;       ///< Fast DDS's sample-lost status, summed over the runs
  std::uint64_t queue_dropped = 0;  ///< over the queue limit, summed over the runs
  std::uint64_t partial_rows_cut = 0;
  std::uint64_t silent_writers = 0;            ///< silent_while_alive
  std::uint64_t estimated_missing_silent = 0;  ///< their estimated_missing, summed
  std::vector<WriterReport> writers;
};

struct RecordingSummary {
  ParentIdentity parent;
  int starts = 1;         ///< recorder runs into this recording
  bool complete = false;  ///< the last run stopped on SIGINT/SIGTERM and flushed everything
  double flush_interval_s = 0.0;
  std::vector<TopicSummary> topics;
};

std::string to_json(const RecordingSummary& summary);

/// Writes `path` through a temporary file and a rename, so a reader never sees half of it.
Result<void> write_summary(const std::string& path, const RecordingSummary& summary);

/// What a restart carries over from the summary of the previous run.
struct PreviousRun {
  ParentIdentity parent;
  int starts = 0;
  std::map<std::string, std::uint64_t> dds_lost;       ///< per topic
  std::map<std::string, std::uint64_t> queue_dropped;  ///< per topic
  /// Per topic, writer_id -> its participant: a writer of the earlier run that stays silent
  /// while its participant is alive is reported like any other.
  std::map<std::string, std::map<std::uint64_t, std::uint64_t>> participants;
};

/// Parses what to_json() wrote; nullopt when `path` is missing or not such a summary.
std::optional<PreviousRun> read_previous_run(const std::string& path);

}  // namespace mrac::recorder
