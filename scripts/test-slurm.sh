#!/usr/bin/env bash
# A sweep spread over workers by Slurm (tests/slurm/): a throwaway PostgreSQL 15
# (scripts/pg-harness.sh) and a throwaway single-node Slurm cluster (scripts/slurm-harness.sh),
# both stopped on exit. Needs root (slurmd runs the jobs) and the packages of install-deps.sh.
set -uo pipefail
cd "$(dirname "$0")/.."
export EELAB_PG_DIR="${EELAB_PG_DIR:-/tmp/eelab-pgs-$$}" EELAB_SLURM_DIR="${EELAB_SLURM_DIR:-/tmp/eelab-slurm-$$}"
trap 'scripts/slurm-harness.sh stop; scripts/pg-harness.sh stop' EXIT
trap 'exit 130' INT TERM
EELAB_TEST_PG_URL="$(scripts/pg-harness.sh start)" || exit 1
SLURM_CONF="$(scripts/slurm-harness.sh start)" || exit 1
export EELAB_TEST_PG_URL SLURM_CONF
export EELAB_BIN="${EELAB_BIN:-$PWD/${BUILD_DIR:-build}/eelab}"
echo "test-slurm: PostgreSQL at $EELAB_TEST_PG_URL, Slurm at $SLURM_CONF"
timeout 900 node --test tests/slurm/
