#!/usr/bin/env bash
# The C++ style check (issue 12): every tracked C++ source and header must be as clang-format-14
# (scripts/install-deps.sh installs it) writes it with the repository's .clang-format. Prints the
# files that differ and fails (exit 1); `scripts/check-format.sh --fix` rewrites them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
cf=${CLANG_FORMAT:-clang-format-14}
command -v "$cf" >/dev/null || { echo "check-format: $cf is missing; run scripts/install-deps.sh" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
if [ "${1:-}" = --fix ]; then
  "$cf" -i "${files[@]}"
  exit 0
fi
bad=0
for f in "${files[@]}"; do
  if ! "$cf" --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "check-format: $f differs from .clang-format (scripts/check-format.sh --fix rewrites it)"
    bad=1
  fi
done
[ "$bad" = 0 ] && echo "check-format: ${#files[@]} C++ files match .clang-format"
exit "$bad"
