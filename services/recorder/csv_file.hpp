#pragma once
/// A topic's CSV file: created with its header for a new recording, or reopened for appending
/// when the recorder restarts into its own recording. Reopening never removes a whole row: it
/// checks the header, cuts only a partial last row (a write cut short by a SIGKILL) and reads
/// every row's ids back for the gap count.
#include <cstdint>
#include <functional>
#include <string>

#include "gap_counter.hpp"
#include "mrac/common/error.hpp"

namespace mrac::recorder {

/// The columns a row's ids are read from (the first three are fixed: receive_ns, writer_id,
/// writer_sequence).
struct IdColumns {
  std::string joint_id;  ///< "" when the topic has none
  std::string sequence;  ///< the topic's own sequence field, "" when none
};

struct CsvFile {
  int fd = -1;                        ///< write-only, O_APPEND when reopened
  std::uint64_t rows = 0;             ///< whole rows already in the file
  std::uint64_t partial_bytes = 0;    ///< bytes of a partial last row that were cut
  std::uint64_t unreadable_rows = 0;  ///< whole rows whose ids did not parse (kept, not counted)
};

/// Creates `path` (truncated) and writes `header` and a newline.
Result<CsvFile> create_csv(const std::string& path, const std::string& header);

/// Reopens `path` for appending; `header` must match its first line. Calls `on_row` for every
/// whole row in file order. A missing or empty file is created as by create_csv().
Result<CsvFile> reopen_csv(const std::string& path, const std::string& header,
                           const IdColumns& columns,
                           const std::function<void(const SampleIds&)>& on_row);

/// Writes `data` (retrying EINTR); the bytes written, less than `size` with errno set on
/// failure.
std::size_t write_all(int fd, const char* data, std::size_t size);

}  // namespace mrac::recorder
