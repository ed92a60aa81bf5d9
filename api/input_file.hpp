#pragma once
// Files named from outside (a command line, a server option): read whole, up to a limit, or the
// reason they cannot be (missing, unreadable, a directory, longer than the limit: a device such
// as /dev/zero never ends). read(2) underneath, so a read error is a reason, never an exception
// from the stream library (libstdc++'s filebuf throws from inside istreambuf_iterator when the
// "file" is a directory).
#include <cstddef>
#include <string>

namespace eelab::api {

// Request, sweep, optimization problem and paper grid files: a thousand times the largest here
// (a sweep file with long value lists is some kilobytes), and what a parse can hold in memory.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{16} << 20;

struct InputFile {
  std::string text;
  std::string error;  // empty when read: "No such file or directory", "longer than 16777216 bytes", ...
  bool ok() const { return error.empty(); }
};

// The whole of `path` ("-": standard input), at most `max_bytes`.
InputFile read_input_file(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace eelab::api
