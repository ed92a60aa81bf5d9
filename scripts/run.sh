#!/usr/bin/env bash
# README's run command: installs what is missing, builds, and runs eelab's main job: the paper's
# default snake robot and ROV, printing their results.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
./build/eelab simulate --preset snake --pretty
./build/eelab simulate --preset rov --pretty
