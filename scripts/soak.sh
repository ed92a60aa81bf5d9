#!/usr/bin/env bash
# Soak: mixed load against a real `eelab serve` on loopback (tests/soak/soak.mjs) for
# SOAK_MINUTES (default 2, as in CI; 30 by hand), RSS and open files sampled every SOAK_SAMPLE_S
# seconds (default 10, 60 from 10 minutes up). Fails on growth after the warm-up beyond
# SOAK_MAX_RSS_GROWTH_MIB (64) or SOAK_MAX_FD_GROWTH (8), a crash, or a 5xx.
# EELAB_BIN: the server to soak (default build/eelab, built with scripts/build.sh if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
export EELAB_BIN="${EELAB_BIN:-${BUILD_DIR:-build}/eelab}"
if [ ! -x "$EELAB_BIN" ]; then
  scripts/build.sh
fi
start=$(date +%s)
node tests/soak/soak.mjs
echo "soak: done in $(( $(date +%s) - start )) s"
