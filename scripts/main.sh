#!/usr/bin/env bash
# The README's main-job command: install, build, then bring up the simulated Rolloottori in the
# office — every service as a process (`actionpool up`), the private PostgreSQL, and the shipped
# periodic Task `patrol` running — and say which commands to try. Runs until Ctrl-C.
# Extra arguments go to `actionpool up` (e.g. --time-scale 5, --tcp).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
if [ -x build/bin/actionpool-hal ] && [ -x build/bin/actionpool-pool ]; then
  exec build/bin/actionpool up --robot tasks/robots/rolloottori.xml --task patrol "$@"
fi
# Until the service executables are part of the build: the embedded Action pool demo.
echo "main.sh: the services are not built (build/bin/actionpool-hal, -pool): running the embedded demo" >&2
exec build/bin/actionpool demo "$@"
