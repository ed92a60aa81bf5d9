#!/usr/bin/env bash
# The dashboard's end-to-end tests (tests/e2e, Playwright) in Debian's Chromium against the real
# `eelab serve` (EELAB_BIN, default build/eelab; it is not built here). Installs what is missing:
# the npm devDependencies (package-lock.json) and the chromium package.
set -euo pipefail
cd "$(dirname "$0")/.."
export EELAB_BIN="${EELAB_BIN:-${BUILD_DIR:-build}/eelab}"
if [ ! -x "$EELAB_BIN" ]; then
  echo "test-e2e: $EELAB_BIN not found; build it first (scripts/build.sh) or set EELAB_BIN" >&2
  exit 1
fi
if [ ! -d node_modules/@playwright/test ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
fi
if [ ! -x /usr/bin/chromium ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends chromium >/dev/null
fi
exec npx playwright test "$@"
