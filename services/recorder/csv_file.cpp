#include "csv_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <limits>
#include <vector>

namespace mrac::recorder {
namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
constexpr std::size_t kChunkBytes = 1U << 20;

std::string system_error(const std::string& what, const std::string& path) {
  return what + " '" + path + "': " + std::strerror(errno);
}

template <class Int>
bool parse_int(const std::string& text, Int& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc{} && end == text.data() + text.size();
}

std::size_t column_index(const std::string& header, const std::string& name) {
  if (name.empty()) {
    return kNone;
  }
  std::size_t index = 0;
  std::size_t begin = 0;
  while (begin <= header.size()) {
    const std::size_t end = std::min(header.find(',', begin), header.size());
    if (header.compare(begin, end - begin, name) == 0) {
      return index;
    }
    ++index;
    begin = end + 1;
  }
  return kNone;
}

// Splits rows and fields (fields in double quotes may hold commas, newlines and doubled
// quotes) and keeps the text of the wanted fields only.
class RowReader {
 public:
  RowReader(const std::string& header, const IdColumns& columns)
      : wanted_{0, 1, 2, column_index(header, columns.joint_id),
                column_index(header, columns.sequence)} {}

  /// Feeds the bytes at file offset `offset`; calls `row(fields)` at the end of each row
  /// (fields in the order of `wanted_`).
  template <class OnRow>
  void feed(const char* data, std::size_t size, std::uint64_t offset, OnRow&& row) {
    for (std::size_t i = 0; i < size; ++i) {
      const char c = data[i];
      if (c == '"') {
        in_quotes_ = !in_quotes_;
      } else if (!in_quotes_ && c == ',') {
        ++field_;
      } else if (!in_quotes_ && c == '\n') {
        row(fields_);
        for (auto& f : fields_) {
          f.clear();
        }
        field_ = 0;
        row_end_ = offset + i + 1;
      } else {
        for (std::size_t k = 0; k < wanted_.size(); ++k) {
          if (wanted_[k] == field_) {
            fields_[k] += c;
          }
        }
      }
    }
  }

  /// The file offset just past the last whole row.
  std::uint64_t row_end() const { return row_end_; }
  void set_row_end(std::uint64_t offset) { row_end_ = offset; }
  bool has(std::size_t k) const { return wanted_[k] != kNone; }

 private:
  std::array<std::size_t, 5> wanted_;
  std::array<std::string, 5> fields_;
  std::size_t field_ = 0;
  bool in_quotes_ = false;
  std::uint64_t row_end_ = 0;
};

}  // namespace

std::size_t write_all(int fd, const char* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      if (n == 0) {
        errno = EIO;
      }
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  return done;
}

Result<CsvFile> create_csv(const std::string& path, const std::string& header) {
  CsvFile file;
  file.fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (file.fd < 0) {
    return fail(system_error("cannot create", path));
  }
  const std::string line = header + '\n';
  if (write_all(file.fd, line.data(), line.size()) != line.size()) {
    const std::string why = system_error("cannot write", path);
    close(file.fd);
    return fail(why);
  }
  return file;
}

Result<CsvFile> reopen_csv(const std::string& path, const std::string& header,
                           const IdColumns& columns,
                           const std::function<void(const SampleIds&)>& on_row) {
  const int fd = open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) {
      return create_csv(path, header);
    }
    return fail(system_error("cannot open", path));
  }
  CsvFile file;
  std::string first_line;
  bool header_done = false;
  std::uint64_t offset = 0;
  RowReader reader(header, columns);
  std::vector<char> chunk(kChunkBytes);
  const auto on_fields = [&](const std::array<std::string, 5>& f) {
    SampleIds ids;
    if (!parse_int(f[0], ids.receive_ns) || !parse_int(f[1], ids.writer_id) ||
        !parse_int(f[2], ids.writer_sequence) ||
        (reader.has(3) && !parse_int(f[3], ids.joint_id))) {
      ++file.unreadable_rows;
      return;
    }
    ids.has_sequence = reader.has(4) && parse_int(f[4], ids.sequence);
    ++file.rows;
    on_row(ids);
  };
  for (;;) {
    const ssize_t n = read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      const std::string why = system_error("cannot read", path);
      close(fd);
      return fail(why);
    }
    if (n == 0) {
      break;
    }
    const auto size = static_cast<std::size_t>(n);
    std::size_t i = 0;
    if (!header_done) {
      const char* newline = static_cast<const char*>(std::memchr(chunk.data(), '\n', size));
      i = newline == nullptr ? size : static_cast<std::size_t>(newline - chunk.data()) + 1;
      first_line.append(chunk.data(), newline == nullptr ? size : i - 1);
      header_done = newline != nullptr;
      if (header_done) {
        if (first_line != header) {
          close(fd);
          return fail("'" + path +
                      "' has other columns than this recorder writes (recorded by another "
                      "version?); not appending to it: move the recording folder away");
        }
        reader.set_row_end(offset + i);
      }
    }
    if (header_done) {
      reader.feed(chunk.data() + i, size - i, offset + i, on_fields);
    }
    offset += size;
  }
  if (!header_done && !header.starts_with(first_line)) {
    close(fd);
    return fail("'" + path + "' does not start with this recorder's header; not appending");
  }
  // Without a whole header line (empty, or cut short) no row can be in the file: row_end 0.
  const std::uint64_t row_end = reader.row_end();
  if (row_end < offset) {
    file.partial_bytes = offset - row_end;
    if (ftruncate(fd, static_cast<off_t>(row_end)) != 0) {
      const std::string why = system_error("cannot cut the partial last row of", path);
      close(fd);
      return fail(why);
    }
  }
  close(fd);
  file.fd = open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (file.fd < 0) {
    return fail(system_error("cannot open", path));
  }
  if (row_end == 0) {
    const std::string line = header + '\n';
    if (write_all(file.fd, line.data(), line.size()) != line.size()) {
      const std::string why = system_error("cannot write", path);
      close(file.fd);
      return fail(why);
    }
  }
  return file;
}

}  // namespace mrac::recorder
