#!/usr/bin/env bash
# README's run command: installs what is missing, builds, and starts the server on an embedded
# SQLite database (./eelab.db), listening on 127.0.0.1:8080 with the dashboard from web/.
# Extra arguments go to `eelab serve` (see `./build/eelab serve --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
exec ./build/eelab serve --db ./eelab.db --web-root web "$@"
