#pragma once
// The recorder node: one CSV per topic under --out, flushed at a fixed interval (at most 1 s)
// and on SIGINT/SIGTERM, so that a SIGKILL loses at most one flush interval. A restart by the
// same parent process (the launcher) appends to the recording; every gap in a writer's
// sequence numbers is counted, logged and written to <out>/summary.json.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <tuple>

#include "mrac/common/error.hpp"
#include "mrac/dds/participant.hpp"
#include "summary.hpp"
#include "topic_recorder.hpp"

namespace mrac::recorder {

struct RecorderOptions {
  std::filesystem::path out_dir;
  double flush_interval_s = 0.5;      ///< (0, 1] s
  std::size_t queue_limit = 1000000;  ///< samples per topic between two flushes
};

class Recorder {
 public:
  /// Creates the folder, opens (or, on a restart, reopens) the files, writes the summary and
  /// creates a reader per topic on `participant` (which must outlive the recorder).
  static Result<std::unique_ptr<Recorder>> create(dds::Participant& participant,
                                                  const RecorderOptions& options);

  /// Flushes every interval until a stop is requested (sleeping in between: needs
  /// service::block_stop_signals() in main), then stops the readers, flushes the
  /// rest and logs the counts. Returns 0, or 1 when a sample was dropped or a write failed.
  int run();

 private:
  Recorder(RecorderOptions options, const dds::NamedPeers& peers)
      : options_(std::move(options)), peers_(&peers) {}
  bool flush_all();
  void note_liveness();
  RecordingSummary summary() const;
  void write_summary_file();
  /// One line: rows, missing samples and gaps per topic, Fast DDS losses, queue drops.
  std::string counts_line(const RecordingSummary& s) const;
  void log_status(bool final_report);

  RecorderOptions options_;
  const dds::NamedPeers* peers_;  ///< the participant's alive peers
  std::string summary_path_;
  ParentIdentity parent_;
  int starts_ = 1;
  bool complete_ = false;
  std::optional<std::int64_t> stop_ns_;  ///< when the stop was requested
  PreviousRun carried_;                  ///< counts of earlier runs into this recording
  std::uint64_t missing_at_last_status_ = 0;
  std::tuple<std::unique_ptr<TopicRecorder<msg::JointState>>,
             std::unique_ptr<TopicRecorder<msg::JointCommand>>,
             std::unique_ptr<TopicRecorder<msg::JointSetpoint>>,
             std::unique_ptr<TopicRecorder<msg::ControllerStatus>>,
             std::unique_ptr<TopicRecorder<msg::SafetyState>>,
             std::unique_ptr<TopicRecorder<msg::MotionRequest>>,
             std::unique_ptr<TopicRecorder<msg::MotionResult>>,
             std::unique_ptr<TopicRecorder<msg::SafetyCommand>>,
             std::unique_ptr<TopicRecorder<msg::GatewayStatus>>>
      topics_;
  bool write_failed_ = false;
  bool summary_failed_ = false;
};

}  // namespace mrac::recorder
