#pragma once
// The subcommands built as programs of their own, beside eelab: `eelab serve` is eelab-serve
// (Boost.Beast, OpenSSL), `eelab optimize` is eelab-optimize (pagmo, NLopt, TBB). The libraries
// only they need are then mapped, relocated and initialised at no other command's start
// (docs/benchmarks.md, "Issue 14 goal 2"). eelab replaces itself with the program (execv: the
// process id, the signals and the exit code are the program's), found in the directory of the
// running executable (/proc/self/exe, a symbolic link's target), as the PostgreSQL module is:
// install the files side by side (docker/Dockerfile).
#include <string>

namespace eelab::cli {

// The file name of the program that runs `command` ("eelab-serve" for "serve"), or nullptr when
// eelab runs the command itself.
const char* sibling_program(const std::string& command);

// Replaces this process with `program`, found beside the running executable, with argv[0]
// "<argv0> <command>" (as `ps` showed it before) and `argv_rest` (null-terminated) after it.
// Returns only when that fails: then 1, after a message on stderr naming the path and the reason.
int exec_sibling(const char* program, const char* argv0, const std::string& command, char** argv_rest);

}  // namespace eelab::cli
