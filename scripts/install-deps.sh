#!/usr/bin/env bash
# Installs what eelab needs to build, test and run on Debian 12 (bookworm). Idempotent: it
# installs only what is missing. Used by README's commands, .ci/run, docker/Dockerfile and
# scripts/fresh-machine-test.sh (which runs it in an empty minbase root: nothing may be assumed,
# not even sudo, curl, git or ca-certificates).
#   EELAB_DEPS=build (default): build + test + run, including Node.js >= 20 and node_modules;
#   EELAB_DEPS=native: build + C++ unit tests, no Node.js (docker/Dockerfile's build stage);
#   EELAB_DEPS=runtime: the shared libraries `eelab` links against (the runtime image).
# scripts/check-deps.sh checks, after a build, that every package the build used is installed by
# this list (directly or as a dependency). A new Debian or npm dependency goes in here.
set -euo pipefail

# Build: the compiler, CMake (find_package in CMakeLists.txt: Eigen3, SUNDIALS, Boost,
# nlohmann_json, Threads, yaml-cpp, SQLite3, GTest, benchmark, pagmo; pkg-config: libpqxx, the
# PostgreSQL store backend, and nlopt_cxx), git (CMake runs `git rev-parse`), python3 (the
# layering test). NLopt and pagmo2 are the optimizers of `eelab optimize`. libssl-dev: OpenSSL,
# the HTTPS/WSS of `eelab serve --tls-cert` (find_package(OpenSSL); linked shared).
native_pkgs=(
  build-essential cmake git pkg-config
  libeigen3-dev libboost-dev nlohmann-json3-dev libsqlite3-dev libsundials-dev libyaml-cpp-dev libpqxx-dev
  libnlopt-cxx-dev libpagmo-dev libssl-dev
  googletest libgtest-dev libbenchmark-dev
  sqlite3 python3
)
# Tests and tools beyond the C++ unit tests: Chromium for Playwright, wrk for the load scripts,
# ca-certificates for npm's HTTPS, e2fsprogs and mount for tests/faults/ (mkfs.ext4, losetup and
# mount of small file systems), clang-14 with its runtime for scripts/fuzz.sh (libFuzzer) and
# scripts/tsan.sh, clang-format-14 for scripts/check-format.sh, ccache for .ci/run's builds.
# The clients (scripts/test-clients.sh, issue 13): Debian's Python with python3-venv (the fresh
# venv of `pip install clients/python`), python3-matplotlib (the plotting example) and
# python3-websocket (Client.stream); GNU Octave with curl (the Octave client's transport: Octave
# 7's webwrite cannot send JSON), gnuplot-nox (off-screen plotting in octave-cli) and
# fonts-freefont-otf (the font Octave's text renderer loads; a recommends we do not install).
# postgresql: the throwaway PostgreSQL 15 of the PostgreSQL backend's tests (scripts/pg-harness.sh);
# prometheus: promtool, which checks GET /metrics (tests/metrics) and deploy/prometheus/;
# slurmctld slurmd slurm-client munge: the throwaway Slurm cluster of scripts/test-slurm.sh;
# nginx and openssl: deploy/nginx/ run for real in front of eelab with TLS (tests/deploy/), and
# the throwaway certificates of tests/tls/ (eelab serve --tls-cert).
# valgrind: the load-independent instruction counts of scripts/bench.sh --issue14 (callgrind).
test_pkgs=(chromium wrk ca-certificates e2fsprogs mount clang-14 libclang-rt-14-dev clang-format-14 ccache postgresql prometheus
  slurmctld slurmd slurm-client munge nginx openssl valgrind
  python3 python3-venv python3-matplotlib python3-websocket
  octave curl gnuplot-nox fonts-freefont-otf)
# The shared libraries of build/eelab, of its programs build/eelab-serve (libssl3) and
# build/eelab-optimize (libnlopt-cxx0, TBB), and of its PostgreSQL module build/eelab-postgres.so
# (libpqxx-6.4, libpq5: the module's alone, loaded for a postgresql:// store only). Their NEEDED
# entries; CVODES carries the serial N_Vector, the dense matrix and solvers in Debian's
# libsundials_cvodes.so.6. scripts/check-deps.sh checks this list against `ldd` of all four.
runtime_pkgs=(libsundials-cvodes6 libsqlite3-0 libyaml-cpp0.7 libpqxx-6.4 libpq5 libssl3 libstdc++6 libnlopt-cxx0 libpagmo8)

# Node.js: the tests need >= 20 (Playwright 1.66, the lockfile's tooling); Debian 12 ships 18.
# When `node` is missing or older, Debian's nodejs + npm are installed, and with that npm the
# official Node.js build from the npm registry's node-linux-<arch> package (an exact version, its
# sha512 checked against the one pinned here) goes to /usr/local/lib/eelab-node-<version>, with
# /usr/local/bin/node in front of Debian's /usr/bin/node on PATH (Debian's npm then runs on it).
node_min_major=20
node_version=20.20.2
declare -A node_integrity=(
  [x64]=sha512-PeHQM8wAdmHtZA1mBocygZxs5LiUWtsJezQTkBd0iY987KpGrD1O2tVEydvMZiuXceRanxt7rjTnDEBwOPujoQ==
  [arm64]=sha512-LCXJnNTFiyGuYBw2gZSI5OBFMbkjAPt8sqD/NKrWoE2QmDgSubTqFng6GaNJ9EJ8HpxBMGcWWpbbcs4Vo+CnGg==
)
node_dir="/usr/local/lib/eelab-node-$node_version"
node_link=/usr/local/bin/node

mode="${EELAB_DEPS:-build}"
case "$mode" in
  runtime) pkgs=("${runtime_pkgs[@]}") ;;
  native) pkgs=("${native_pkgs[@]}") ;;
  build) pkgs=("${native_pkgs[@]}" "${test_pkgs[@]}") ;;
  *) echo "install-deps: EELAB_DEPS=$mode is not one of build, native, runtime" >&2; exit 2 ;;
esac
if [ "${1:-}" = --list ]; then  # the package list of this mode (scripts/check-deps.sh reads it)
  printf '%s\n' "${pkgs[@]}"
  [ "$mode" = build ] && printf '%s\n' nodejs npm
  exit 0
fi

node_ok() {
  command -v node >/dev/null 2>&1 || return 1
  local major
  major="$(node -p 'process.versions.node.split(".")[0]' 2>/dev/null)" || return 1
  [ "$major" -ge "$node_min_major" ] 2>/dev/null
}

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

need_node=0
if [ "$mode" = build ] && ! node_ok; then
  need_node=1
  pkgs+=(nodejs npm)
fi

missing=()
for p in "${pkgs[@]}"; do installed "$p" || missing+=("$p"); done

SUDO=()
if [ "$(id -u)" -ne 0 ]; then
  if [ ${#missing[@]} -gt 0 ] || [ $need_node = 1 ]; then
    command -v sudo >/dev/null || {
      echo "install-deps: missing ${missing[*]:-Node.js >= $node_min_major}; run this script as root (there is no sudo here)" >&2
      exit 1
    }
  fi
  SUDO=(sudo)
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} Debian packages present"
else
  echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${SUDO[@]}" apt-get update -qq
  "${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done"
fi

if [ $need_node = 1 ]; then
  case "$(dpkg --print-architecture)" in
    amd64) node_arch=x64 ;;
    arm64) node_arch=arm64 ;;
    *) echo "install-deps: no pinned Node.js $node_version for $(dpkg --print-architecture); install Node.js >= $node_min_major yourself" >&2; exit 1 ;;
  esac
  if [ -e "$node_link" ] && ! grep -qs "eelab-node" "$node_link"; then
    echo "install-deps: $node_link exists and is older than Node.js $node_min_major; remove or upgrade it" >&2
    exit 1
  fi
  echo "install-deps: Node.js $(/usr/bin/node --version 2>/dev/null || echo missing) is older than $node_min_major; installing node-linux-$node_arch@$node_version from the npm registry"
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
  (cd "$tmp" && /usr/bin/node /usr/bin/npm pack --silent --loglevel=error "node-linux-$node_arch@$node_version" >/dev/null)
  tgz="$tmp/node-linux-$node_arch-$node_version.tgz"
  got="sha512-$(/usr/bin/node -e 'const c=require("crypto"),f=require("fs");process.stdout.write(c.createHash("sha512").update(f.readFileSync(process.argv[1])).digest("base64"))' "$tgz")"
  if [ "$got" != "${node_integrity[$node_arch]}" ]; then
    echo "install-deps: node-linux-$node_arch@$node_version has integrity $got, expected ${node_integrity[$node_arch]}" >&2
    exit 1
  fi
  "${SUDO[@]}" rm -rf "$node_dir.new"
  "${SUDO[@]}" mkdir -p "$node_dir.new"
  "${SUDO[@]}" tar -xzf "$tgz" -C "$node_dir.new" --strip-components=1 --no-same-owner package/bin package/LICENSE
  "${SUDO[@]}" rm -rf "$node_dir"
  "${SUDO[@]}" mv "$node_dir.new" "$node_dir"
  # A two-line wrapper rather than a symbolic link: --use-openssl-ca makes this build trust the
  # system's CA store (/etc/ssl/certs, update-ca-certificates), as Debian's own node does.
  printf '#!/bin/sh\n# eelab-node (scripts/install-deps.sh): Node.js %s from the npm registry\nexec %s/bin/node --use-openssl-ca "$@"\n' \
    "$node_version" "$node_dir" | "${SUDO[@]}" tee "$node_link.new" >/dev/null
  "${SUDO[@]}" chmod 755 "$node_link.new"
  "${SUDO[@]}" mv "$node_link.new" "$node_link"
  hash -r
  node_ok || { echo "install-deps: $(command -v node) is $(node --version 2>&1), still not >= $node_min_major (is /usr/local/bin first on PATH?)" >&2; exit 1; }
  echo "install-deps: node $(node --version) at $node_link, npm $(npm --version)"
fi

# The test tooling, exactly as locked in package-lock.json (Chromium is Debian's: no download).
if [ "$mode" = build ]; then
  cd "$(dirname "$0")/.."
  if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
    echo "install-deps: npm ci"
    PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
  fi
fi
