# Runs a program with the arguments of a NUL-separated file (program first), byte for byte, in
# this process (execv: its exit code and signal are the caller's to see), with at most 8 GiB of
# address space, so that an unbounded allocation aborts instead of taking the machine's memory
# (CLI_FUZZ_AS_LIMIT_GIB: another limit; 0: none, for a build with AddressSanitizer, whose shadow
# memory needs terabytes of address space). Used by tests/fuzz/cli_args.test.mjs.
import os
import resource
import sys

LIMIT = int(os.environ.get("CLI_FUZZ_AS_LIMIT_GIB", "8")) << 30
with open(sys.argv[1], "rb") as f:
    argv = f.read().split(b"\0")
if LIMIT:
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT, LIMIT))
os.execv(argv[0], argv)
