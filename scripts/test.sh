#!/usr/bin/env bash
# README's test command: installs what is missing, builds, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j2
# Copy-paste detector over the non-test sources (jscpd; fails above 1 % duplicated lines).
DUP_REPORT_DIR="${BUILD_DIR:-build}/duplication" scripts/check-duplication.sh
# The C++ sources as .clang-format writes them.
scripts/check-format.sh
# The REST contract and integration tests (Spectral, Prism, fuzzing) against the real server.
scripts/test-integration.sh
# Live sessions, the WebSocket stream, sweeps, the hardening cases, real store faults and
# /metrics (checked with promtool) against the real server, deploy/nginx/ in front of it, and the
# server's own TLS (--tls-cert/--tls-key, tests/tls).
EELAB_BIN="${BUILD_DIR:-build}/eelab" node --test tests/stream/ tests/sweeps/ tests/hardening/ tests/faults/ tests/metrics/ tests/deploy/ tests/optimizations/ tests/tls/
# The store contract on both backends, then the REST, stream, sweep, hardening, metrics and
# worker suites against `eelab serve --db postgresql://…` on a throwaway PostgreSQL 15.
scripts/test-postgres.sh
# The Python and MATLAB/Octave clients against the real server (issue 13).
EELAB_BIN="${BUILD_DIR:-build}/eelab" scripts/test-clients.sh
# The dashboard in Debian's Chromium (Playwright).
EELAB_BIN="${BUILD_DIR:-build}/eelab" scripts/test-e2e.sh
