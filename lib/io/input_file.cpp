#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace vic {

std::string read_input_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    throw_bad_input(path, 0, error == ENOENT ? "no such file" : std::string("cannot open: ") + std::strerror(error));
  }
  struct stat info {};
  int error = ::fstat(fd, &info) != 0 ? errno : 0;
  if (error == 0 && S_ISDIR(info.st_mode)) error = EISDIR;
  std::string text;
  if (error == 0) {
    // One read for a regular file; the loop also serves files that grow and pipes (st_size 0).
    text.resize(static_cast<size_t>(info.st_size) + 1);
    size_t filled = 0;
    for (;;) {
      if (filled == text.size()) text.resize(2 * text.size() + 4096);
      const ssize_t n = ::read(fd, &text[filled], text.size() - filled);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        error = errno;
        break;
      }
      if (n == 0) break;
      filled += static_cast<size_t>(n);
    }
    text.resize(filled);
  }
  ::close(fd);
  if (error != 0) throw_bad_input(path, 0, std::string("cannot read: ") + std::strerror(error));
  return text;
}

}  // namespace vic
