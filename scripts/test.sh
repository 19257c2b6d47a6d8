#!/usr/bin/env bash
# The README's test command: install what is missing, build everything, run every test.
# Tests that need PostgreSQL start their own private cluster; services use ephemeral ports.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${ACTIONPOOL_TEST_JOBS:-2}" --timeout 600
