#include "gap_counter.hpp"

#include <algorithm>

namespace mrac::recorder {

GapCounter::Verdict GapCounter::observe(const SampleIds& sample, bool restored) {
  const auto [it, first] = index_.try_emplace(sample.writer_id, writers_.size());
  if (first) {
    WriterGaps w;
    w.writer_id = sample.writer_id;
    w.joint_id = sample.joint_id;
    w.first_writer_sequence = sample.writer_sequence;
    w.last_writer_sequence = sample.writer_sequence - 1;
    w.first_receive_ns = sample.receive_ns;
    w.last_receive_ns = sample.receive_ns;
    writers_.push_back(w);
  }
  WriterGaps& w = writers_[it->second];
  if (sample.writer_sequence <= w.last_writer_sequence) {
    ++w.duplicates;
    return Verdict::kDuplicate;
  }
  const auto missing =
      static_cast<std::uint64_t>(sample.writer_sequence - w.last_writer_sequence - 1);
  if (missing > 0) {
    const Gap gap{missing, w.last_writer_sequence, w.last_receive_ns,
                  sample.receive_ns - w.last_receive_ns};
    w.missing += missing;
    ++w.gaps;
    if (w.last_restored && !restored) {
      w.missing_across_restart += missing;
    }
    if (gap.missing > w.largest.missing) {
      w.largest = gap;
    }
  }
  if (sample.has_sequence) {
    const auto key = std::make_pair(sample.writer_id, sample.joint_id);
    const auto [last, new_stream] = last_sequence_.try_emplace(key, sample.sequence);
    if (!new_stream) {
      if (sample.sequence > last->second + 1) {
        w.sequence_missing += sample.sequence - last->second - 1;
      }
      last->second = std::max(last->second, sample.sequence);
    }
  }
  ++w.samples;
  if (sample.participant != 0) {
    w.participant = sample.participant;
  }
  w.last_writer_sequence = sample.writer_sequence;
  w.last_receive_ns = sample.receive_ns;
  w.last_restored = restored;
  return Verdict::kNew;
}

bool GapCounter::seen(const SampleIds& sample) const {
  const auto it = index_.find(sample.writer_id);
  return it != index_.end() && sample.writer_sequence <= writers_[it->second].last_writer_sequence;
}

void GapCounter::set_participant(std::uint64_t writer_id, std::uint64_t participant) {
  if (const auto it = index_.find(writer_id); it != index_.end()) {
    writers_[it->second].participant = participant;
  }
}

Silence silence_of(const WriterGaps& w, std::int64_t now_ns) {
  Silence s;
  s.silent_ns = std::max<std::int64_t>(0, now_ns - w.last_receive_ns);
  const std::int64_t span_ns = w.last_receive_ns - w.first_receive_ns;
  if (w.samples >= 2 && span_ns > 0) {
    const double per_ns = static_cast<double>(w.samples - 1) / static_cast<double>(span_ns);
    s.estimated_missing = static_cast<std::uint64_t>(per_ns * static_cast<double>(s.silent_ns));
  }
  return s;
}

GapTotals GapCounter::totals() const {
  GapTotals t;
  for (const auto& w : writers_) {
    t.samples += w.samples;
    t.missing += w.missing;
    t.gaps += w.gaps;
    t.missing_across_restart += w.missing_across_restart;
    t.sequence_missing += w.sequence_missing;
    t.duplicates += w.duplicates;
    if (w.largest.missing > t.largest.missing) {
      t.largest = w.largest;
    }
  }
  return t;
}

}  // namespace mrac::recorder
