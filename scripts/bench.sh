#!/usr/bin/env bash
# Runs every benchmark in test/bench; each prints `<name> key=value ...` lines (SPEC §9).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
for b in build/bench/*; do
  [ -x "$b" ] || continue
  echo "# $(basename "$b")"
  "$b"
done
