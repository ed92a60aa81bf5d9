#!/usr/bin/env bash
# Installs what eelab needs to build, test and run on Debian 12 (bookworm). Idempotent: it
# installs only the packages that are missing. Used by README's commands, .ci/run and
# docker/Dockerfile. Set EELAB_DEPS=runtime for the runtime libraries only.
set -euo pipefail

build_pkgs=(
  build-essential cmake git pkg-config
  libeigen3-dev libboost-dev nlohmann-json3-dev libsqlite3-dev sqlite3 libsundials-dev
  googletest libgtest-dev libbenchmark-dev
)
runtime_pkgs=(libsundials-cvodes6 libsqlite3-0 libstdc++6)

case "${EELAB_DEPS:-build}" in
  runtime) pkgs=("${runtime_pkgs[@]}") ;;
  *) pkgs=("${build_pkgs[@]}") ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
