#!/usr/bin/env bash
# Installs what eelab needs to build, test and run on Debian 12 (bookworm). Idempotent: it
# installs only the packages that are missing. Used by README's commands, .ci/run and
# docker/Dockerfile. EELAB_DEPS=runtime: the runtime libraries only; EELAB_DEPS=native: no Node.js.
set -euo pipefail

build_pkgs=(
  build-essential cmake git pkg-config
  libeigen3-dev libboost-dev nlohmann-json3-dev libsqlite3-dev sqlite3 libsundials-dev
  googletest libgtest-dev libbenchmark-dev
  wrk chromium
  e2fsprogs mount  # tests/faults/: mkfs.ext4/e2fsck and mount/losetup for the small file systems
  clang-14 libclang-rt-14-dev  # scripts/fuzz.sh (libFuzzer) and scripts/tsan.sh
)
runtime_pkgs=(libsundials-cvodes6 libsqlite3-0 libyaml-cpp0.7 libstdc++6)

case "${EELAB_DEPS:-build}" in
  runtime) pkgs=("${runtime_pkgs[@]}") ;;
  *) pkgs=("${build_pkgs[@]}") ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} Debian packages present"
else
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done"
fi

# Node.js (>= 18) and the test tooling from package-lock.json, for the integration tests
# (EELAB_DEPS=native skips them: C++ build and unit tests only, as in docker/Dockerfile).
if [ "${EELAB_DEPS:-build}" = build ]; then
  if ! command -v node >/dev/null 2>&1; then
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
  fi
  cd "$(dirname "$0")/.."
  if [ ! -d node_modules ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
    PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
  fi
fi
