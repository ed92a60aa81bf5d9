#!/usr/bin/env bash
# The dashboard's end-to-end tests (tests/e2e, Playwright) in Debian's Chromium against the real
# `eelab serve` (EELAB_BIN, default build/eelab; it is not built here). Installs the npm
# devDependencies (package-lock.json) when they are missing; Chromium comes from install-deps.sh.
# Without arguments it first runs tests/web/ (node --test: the pure helpers of web/js).
set -euo pipefail
cd "$(dirname "$0")/.."
export EELAB_BIN="${EELAB_BIN:-${BUILD_DIR:-build}/eelab}"
if [ ! -x "$EELAB_BIN" ]; then
  echo "test-e2e: $EELAB_BIN not found; build it first (scripts/build.sh) or set EELAB_BIN" >&2
  exit 1
fi
if [ -L node_modules ]; then
  # A node_modules shared from another checkout (a git worktree's symlink): npm ci would empty the
  # other checkout's copy through the link, so it is used as it is, never reinstalled from here.
  if [ ! -d node_modules/@playwright/test ]; then
    echo "test-e2e: node_modules is a symlink to $(readlink node_modules) without @playwright/test; install there" >&2
    exit 1
  fi
elif [ ! -d node_modules/@playwright/test ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
fi
if [ ! -x "${CHROMIUM_BIN:-/usr/bin/chromium}" ]; then
  # Not installed here on purpose: scripts/install-deps.sh is the one list (a package missing from
  # it must make scripts/fresh-machine-test.sh fail, not be patched up on the way).
  echo "test-e2e: ${CHROMIUM_BIN:-/usr/bin/chromium} not found; scripts/install-deps.sh installs Debian's chromium" >&2
  exit 1
fi
# The dashboard's pure helpers first (web/js/ticks.js, web/js/mission.js; no browser, a second).
if [ $# -eq 0 ]; then node --disable-warning=MODULE_TYPELESS_PACKAGE_JSON --test tests/web/; fi
exec npx playwright test "$@"
