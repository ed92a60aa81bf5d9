// The one-process lock of the SQLite store (see db/internal/store_lock.hpp).
#include "db/internal/store_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "db/errors.hpp"

namespace eelab::db::detail {

// flock()s "<path>.lock" (created if missing, never removed: removing a lock file races with the
// next process taking it) and writes our pid into it. Returns the descriptor, which holds the
// lock until it is closed or the process dies (kill -9 included). A side file, not the database:
// SQLite's own POSIX locks on the database are dropped by any close() of that file in the
// process, and the side file keeps the -wal and -shm files out of it.
int lock_store(const std::string& path) {
  using R = OpenError::Reason;
  const std::string lock_path = path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw OpenError(R::io, path, "cannot open the lock file " + lock_path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const auto n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    std::string holder(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    if (err == EWOULDBLOCK)
      throw OpenError(R::locked, path,
                      "another process" + (holder.empty() ? std::string() : " (pid " + holder + ")") +
                          " has it open (" + lock_path + " is locked); stop that server or use another database");
    throw OpenError(R::io, path, "cannot lock " + lock_path + ": " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // the pid is informative only
  }
  return fd;
}

}  // namespace eelab::db::detail
