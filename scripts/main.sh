#!/usr/bin/env bash
# The README's main-job command: install, build, start the private PostgreSQL, run the robot.
# Until the services land, this runs the Action pool engine on a shipped example and prints what
# happens (see README).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
exec build/actionpool demo "$@"
