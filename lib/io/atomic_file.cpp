#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "common/error.hpp"

namespace vic {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void throw_io(const std::string& path, const std::string& reason) {
  throw Error(VIC_ERROR_IO, path + ": " + reason);
}

std::string errno_text(int error) { return std::strerror(error); }

// Writes all of `size` bytes, retrying short writes and EINTR. Returns 0 or an errno value.
int write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return 0;
}

// Opens a new, uniquely named temporary file beside `path` with mode 0666 & ~umask (open applies
// the umask, so the final file gets the permissions a plain create would have given it).
int open_temporary(const fs::path& path, std::string* temporary) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    *temporary = (path.parent_path() / ("." + path.filename().string() + ".tmp." +
                                        std::to_string(::getpid()) + "." +
                                        std::to_string(counter.fetch_add(1))))
                     .string();
    const int fd = ::open(temporary->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

// Makes a completed rename durable; failure here cannot undo the rename, so it is not reported.
void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void make_directories(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw_io(path, "cannot create folder: " + ec.message());
  if (!fs::is_directory(path, ec)) throw_io(path, "exists and is not a folder");
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const fs::path target(path);
  if (target.filename().empty()) throw_io(path, "not a file name");
  make_directories(target.parent_path().string());

  std::string temporary;
  const int fd = open_temporary(target, &temporary);
  if (fd < 0) throw_io(path, "cannot create a temporary file: " + errno_text(errno));

  int error = write_all(fd, content.data(), content.size());
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw_io(path, "cannot write: " + errno_text(error));
  }
  sync_folder(target.parent_path());
}

}  // namespace vic
