#!/usr/bin/env bash
# The Python and MATLAB/Octave clients (issue 13; clients/python, clients/matlab) against real
# `eelab serve` processes on loopback ephemeral ports, with fresh SQLite files:
#   1. tests/clients/python: eelab_client through Prism's validating proxy (runs, pages, samples,
#      a 422 as EelabError, a token server, sweeps, the paper study, the WebSocket stream);
#      the examples to completion (the PNG's size read from its header); `pip install
#      clients/python` in a fresh venv, offline;
#   2. tests/clients/matlab: the Octave suite (octave-cli) through Prism, and the Octave examples.
# The server is $EELAB_BIN (default ${BUILD_DIR:-build}/eelab; this script does not build it).
# Python is $PYTHON (default Debian's /usr/bin/python3, which sees python3-matplotlib and
# python3-websocket). Every process the tests start is stopped; the whole run is bounded by
# EELAB_CLIENTS_TIMEOUT seconds (default 600).
set -euo pipefail
cd "$(dirname "$0")/.."
export EELAB_BIN="$(realpath -m "${EELAB_BIN:-${BUILD_DIR:-build}/eelab}")"
PYTHON="${PYTHON:-/usr/bin/python3}"
export PYTHON
[ -x "$EELAB_BIN" ] || { echo "test-clients: $EELAB_BIN is missing: build it (scripts/build.sh) or set EELAB_BIN" >&2; exit 1; }
for tool in "$PYTHON" octave-cli curl node; do
  command -v "$tool" >/dev/null || { echo "test-clients: $tool is missing (scripts/install-deps.sh installs it)" >&2; exit 1; }
done
[ -f node_modules/@stoplight/prism-cli/dist/index.js ] || { echo "test-clients: Prism is missing: npm ci (scripts/install-deps.sh runs it)" >&2; exit 1; }
budget="${EELAB_CLIENTS_TIMEOUT:-600}"
t0=$(date +%s)
echo "test-clients: Python client (tests/clients/python), server $EELAB_BIN"
PYTHONDONTWRITEBYTECODE=1 timeout "$budget" "$PYTHON" -m unittest discover -s tests/clients/python -p 'test_*.py' -v
t1=$(date +%s)
echo "test-clients: MATLAB/Octave client (tests/clients/matlab), $(octave-cli --version | head -1)"
PYTHONDONTWRITEBYTECODE=1 timeout "$(( budget > t1 - t0 ? budget - (t1 - t0) : 1 ))" "$PYTHON" -m unittest discover -s tests/clients/matlab -p 'test_*.py' -v
t2=$(date +%s)
echo "test-clients: passed (Python $(( t1 - t0 )) s, Octave $(( t2 - t1 )) s)"
