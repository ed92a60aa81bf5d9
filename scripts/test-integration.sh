#!/usr/bin/env bash
# The contract and integration tests of `eelab serve` (issue 4):
#   1. installs the Node tooling (npm ci) when node_modules is missing or older than the lockfile;
#   2. builds eelab and eelab_db_seed into ${BUILD_DIR:-build} when needed (incremental);
#   3. lints api/openapi.yaml with Spectral (tests/contract/.spectral.yaml);
#   4. runs tests/integration/ and tests/contract/ with node --test: the real server on loopback
#      ports with temporary databases, every request through Prism's validating proxy, and the
#      fast-check fuzzing of invalid input.
# Exits non-zero on any failure. Loopback only; every test stops its processes and removes its
# temporary files. FUZZ_SEED=N replays a fuzzing run.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${BUILD_DIR:-build}"

for tool in node npm cmake sqlite3; do
  command -v "$tool" >/dev/null || { echo "test-integration: $tool is missing (scripts/install-deps.sh installs them, Node.js >= 20 included)" >&2; exit 1; }
done
node_major="$(node -p 'process.versions.node.split(".")[0]')"
if [ "$node_major" -lt 20 ]; then
  echo "test-integration: Node $(node --version) is too old, 20 or newer is needed (scripts/install-deps.sh installs 20 when node is older)" >&2
  exit 1
fi

# 1. Node dependencies, exactly as locked.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ] ||
   [ package.json -nt node_modules/.package-lock.json ]; then
  echo "test-integration: npm ci"
  npm ci --no-audit --no-fund --loglevel=error
fi

# 2. The server and the seeding tool (a no-op when they are up to date).
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build_dir" -j"${JOBS:-2}" --target eelab eelab_db_seed
export EELAB_BIN="$PWD/$build_dir/eelab"

# 3. The spec.
npm run --silent lint:openapi

# 4. The tests (files one after another; each test bounds its own waits, this bounds the whole).
timeout "${EELAB_IT_TIMEOUT:-1200}" node --test --test-concurrency=1 tests/integration/ tests/contract/
