#!/usr/bin/env bash
# Copy-paste detector (issue 12): jscpd (package.json, installed by scripts/install-deps.sh's
# npm ci) over the C++ and JavaScript sources outside the tests. Fails (exit 1) when more than
# EELAB_DUP_THRESHOLD percent (1 by default; 0.42 % when this was written) of those lines are
# duplicated blocks of at least 8 lines and 70 tokens. The report goes to the console and to
# ${DUP_REPORT_DIR:-build/duplication}/jscpd-report.json.
set -euo pipefail
cd "$(dirname "$0")/.."
jscpd=node_modules/.bin/jscpd
if [ ! -x "$jscpd" ]; then
  echo "check-duplication: $jscpd is missing; run scripts/install-deps.sh (npm ci)" >&2
  exit 2
fi
threshold=${EELAB_DUP_THRESHOLD:-1}
report_dir=${DUP_REPORT_DIR:-build/duplication}
mkdir -p "$report_dir"
# Sources only: tests (their fixtures repeat by design), benchmarks, generated and vendored
# files are left out.
exec "$jscpd" --format cpp,javascript --min-tokens 70 --min-lines 8 --threshold "$threshold" \
  --ignore "**/tests/**,**/build/**,**/node_modules/**,**/bench/**,**/web/vendor/**" \
  --reporters console,json --output "$report_dir" \
  api models sim db sweep server cli optimize web/js
