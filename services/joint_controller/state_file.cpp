#include "state_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace mrac::joint {
namespace {

std::unexpected<Error> os_error(const std::string& what, const std::string& path) {
  return fail("saving the adapted state: " + what + " " + path + ": " + std::strerror(errno));
}

}  // namespace

Result<void> write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return os_error("cannot create", temp);
  }
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      auto error = os_error("cannot write", temp);
      ::close(fd);
      return error;
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    auto error = os_error("cannot fsync", temp);
    ::close(fd);
    return error;
  }
  if (::close(fd) != 0) {
    return os_error("cannot close", temp);
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    return os_error("cannot rename " + temp + " to", path);
  }
  // The rename is durable once the folder's entry is.
  std::string folder = std::filesystem::path(path).parent_path().string();
  if (folder.empty()) {
    folder = ".";
  }
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) {
    return os_error("cannot open the folder", folder);
  }
  const int synced = ::fsync(dir);
  ::close(dir);
  if (synced != 0) {
    return os_error("cannot fsync the folder", folder);
  }
  return {};
}

}  // namespace mrac::joint
