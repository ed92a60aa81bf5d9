#include "api/input_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace eelab::api {

InputFile read_input_file(const std::string& path, std::size_t max_bytes) {
  InputFile f;
  const bool standard_input = path == "-";
  const int fd = standard_input ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    f.error = std::strerror(errno);
    return f;
  }
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      f.error = std::strerror(errno);  // EISDIR for a directory
      break;
    }
    if (n == 0) break;
    if (static_cast<std::size_t>(n) > max_bytes - f.text.size()) {
      f.error = "longer than " + std::to_string(max_bytes) + " bytes";
      break;
    }
    f.text.append(buf, static_cast<std::size_t>(n));
  }
  if (!standard_input) ::close(fd);
  if (!f.ok()) f.text.clear();
  return f;
}

}  // namespace eelab::api
