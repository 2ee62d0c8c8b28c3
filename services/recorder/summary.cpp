#include "summary.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mrac/common/text.hpp"

namespace mrac::recorder {
namespace {

std::string ms(std::int64_t ns) { return fixed_text(static_cast<double>(ns) * 1e-6, 3); }

std::string field(const char* name, std::uint64_t value) {
  return std::string("\"") + name + "\": " + std::to_string(value);
}

std::string field(const char* name, std::int64_t value) {
  return std::string("\"") + name + "\": " + std::to_string(value);
}

std::string largest_json(const Gap& g) {
  return field("largest_gap_samples", g.missing) + ", \"largest_gap_ms\": " + ms(g.span_ns) + ", " +
         field("largest_gap_after_receive_ns", g.after_receive_ns);
}

std::string writer_json(const WriterReport& r) {
  const WriterGaps& w = r.gaps;
  return "        {" + field("writer_id", w.writer_id) + ", " +
         field("participant", w.participant) + ", " +
         field("joint_id", static_cast<std::uint64_t>(w.joint_id)) + ", " +
         field("samples", w.samples) + ", " +
         field("first_writer_sequence", w.first_writer_sequence) + ", " +
         field("last_writer_sequence", w.last_writer_sequence) + ", " +
         field("missing", w.missing) + ", " + field("gaps", w.gaps) + ", " +
         field("missing_across_restart", w.missing_across_restart) + ", " +
         largest_json(w.largest) + ", " + field("sequence_missing", w.sequence_missing) + ", " +
         field("duplicates", w.duplicates) + ",\n         " +
         field("last_receive_ns", w.last_receive_ns) +
         ", \"participant_alive\": " + (r.participant_alive ? "true" : "false") +
         ", \"silent_ms\": " + ms(r.silence.silent_ns) +
         ", \"silent_while_alive\": " + (r.silent_while_alive ? "true" : "false") + ", " +
         field("estimated_missing_while_silent",
               r.silent_while_alive ? r.silence.estimated_missing : std::uint64_t{0}) +
         "}";
}

std::string topic_json(const TopicSummary& t) {
  std::string out = "    {\"topic\": " + json_string(t.topic) +
                    ", \"sequence_field\": " + json_string(t.sequence_field) + ",\n     " +
                    field("recorded", t.recorded) + ", " + field("missing", t.gaps.missing) + ", " +
                    field("gaps", t.gaps.gaps) + ", " +
                    field("missing_across_restart", t.gaps.missing_across_restart) + ", " +
                    largest_json(t.gaps.largest) + ",\n     " +
                    field("sequence_missing", t.gaps.sequence_missing) + ", " +
                    field("dds_lost", t.dds_lost) + ", " + field("queue_dropped", t.queue_dropped) +
                    ", " + field("duplicates", t.gaps.duplicates) + ", " +
                    field("partial_rows_cut", t.partial_rows_cut) + ",\n     " +
                    field("silent_writers", t.silent_writers) + ", " +
                    field("estimated_missing_while_silent", t.estimated_missing_silent) +
                    ",\n     \"writers\": [";
  for (std::size_t i = 0; i < t.writers.size(); ++i) {
    out += (i == 0 ? "\n" : ",\n") + writer_json(t.writers[i]);
  }
  return out + "]}";
}

// The number after `"key": ` at or after `from`.
template <class Int>
std::optional<Int> number_after(const std::string& text, std::size_t from, const std::string& key) {
  const std::string needle = "\"" + key + "\": ";
  const std::size_t at = text.find(needle, from);
  if (at == std::string::npos) {
    return std::nullopt;
  }
  Int value{};
  const char* begin = text.data() + at + needle.size();
  const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), value);
  if (ec != std::errc{} || end == begin) {
    return std::nullopt;
  }
  return value;
}

}  // namespace

WriterReport report_writer(const WriterGaps& gaps, bool participant_alive, std::int64_t now_ns) {
  WriterReport r;
  r.gaps = gaps;
  r.participant_alive = participant_alive;
  r.silence = silence_of(gaps, now_ns);
  r.silent_while_alive = participant_alive && r.silence.silent_ns > kSilentWhileAliveNs;
  return r;
}

ParentIdentity parent_identity() {
  ParentIdentity id;
  id.pid = getppid();
  std::ifstream in("/proc/" + std::to_string(id.pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Fields after the command name "(...)": state is field 3, starttime field 22.
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos) {
    return id;
  }
  std::istringstream fields(stat.substr(close + 1));
  std::string value;
  for (int i = 3; i <= 22 && (fields >> value); ++i) {
    if (i == 22) {
      std::from_chars(value.data(), value.data() + value.size(), id.start_ticks);
    }
  }
  return id;
}

std::string to_json(const RecordingSummary& s) {
  GapTotals all;
  std::uint64_t recorded = 0;
  std::uint64_t dds_lost = 0;
  std::uint64_t queue_dropped = 0;
  std::uint64_t silent_writers = 0;
  std::uint64_t estimated_missing_silent = 0;
  for (const auto& t : s.topics) {
    recorded += t.recorded;
    silent_writers += t.silent_writers;
    estimated_missing_silent += t.estimated_missing_silent;
    all.missing += t.gaps.missing;
    all.gaps += t.gaps.gaps;
    all.missing_across_restart += t.gaps.missing_across_restart;
    all.sequence_missing += t.gaps.sequence_missing;
    dds_lost += t.dds_lost;
    queue_dropped += t.queue_dropped;
  }
  std::string out =
      "{\n  \"parent\": {" + field("pid", s.parent.pid) + ", " +
      field("start_ticks", s.parent.start_ticks) + "},\n  " +
      field("starts", static_cast<std::int64_t>(s.starts)) +
      ", \"complete\": " + (s.complete ? "true" : "false") +
      ", \"flush_interval_s\": " + number_text(s.flush_interval_s, 6) + ",\n  \"totals\": {" +
      field("recorded", recorded) + ", " + field("missing", all.missing) + ", " +
      field("gaps", all.gaps) + ", " + field("missing_across_restart", all.missing_across_restart) +
      ", " + field("sequence_missing", all.sequence_missing) + ", " + field("dds_lost", dds_lost) +
      ", " + field("queue_dropped", queue_dropped) + ", " +
      field("silent_writers", silent_writers) + ", " +
      field("estimated_missing_while_silent", estimated_missing_silent) + "},\n  \"topics\": [\n";
  for (std::size_t i = 0; i < s.topics.size(); ++i) {
    out += topic_json(s.topics[i]) + (i + 1 < s.topics.size() ? ",\n" : "\n");
  }
  return out + "  ]\n}\n";
}

Result<void> write_summary(const std::string& path, const RecordingSummary& summary) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << to_json(summary);
    if (!out.flush()) {
      return fail("cannot write '" + tmp + "': " + std::strerror(errno));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return fail("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno));
  }
  return {};
}

std::optional<PreviousRun> read_previous_run(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return std::nullopt;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  PreviousRun run;
  const auto pid = number_after<std::int64_t>(text, 0, "pid");
  const auto ticks = number_after<std::uint64_t>(text, 0, "start_ticks");
  const auto starts = number_after<int>(text, 0, "starts");
  if (!pid || !ticks || !starts) {
    return std::nullopt;
  }
  run.parent = {*pid, *ticks};
  run.starts = *starts;
  const std::string topic_key = "{\"topic\": \"";
  for (std::size_t at = text.find(topic_key); at != std::string::npos;
       at = text.find(topic_key, at + 1)) {
    const std::size_t name_begin = at + topic_key.size();
    const std::string name = text.substr(name_begin, text.find('"', name_begin) - name_begin);
    run.dds_lost[name] = number_after<std::uint64_t>(text, at, "dds_lost").value_or(0);
    run.queue_dropped[name] = number_after<std::uint64_t>(text, at, "queue_dropped").value_or(0);
    const std::size_t end = text.find(topic_key, name_begin);
    const std::string writer_key = "{\"writer_id\": ";
    for (std::size_t w = text.find(writer_key, at); w < end; w = text.find(writer_key, w + 1)) {
      const auto id = number_after<std::uint64_t>(text, w, "writer_id");
      const auto participant = number_after<std::uint64_t>(text, w, "participant");
      if (id && participant && *participant != 0) {
        run.participants[name][*id] = *participant;
      }
    }
  }
  return run;
}

}  // namespace mrac::recorder
