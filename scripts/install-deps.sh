#!/usr/bin/env bash
# Installs the Debian packages ActionPool needs (Debian 12). Idempotent: installs only what is
# missing. Usage: scripts/install-deps.sh [--with-browser]   (as root, or with sudo available)
set -euo pipefail
pkgs=(build-essential cmake pkg-config git ca-certificates
      libzmq3-dev cppzmq-dev libcpp-httplib-dev nlohmann-json3-dev libpugixml-dev
      libpqxx-dev libeigen3-dev libopencv-dev doctest-dev libvalijson-dev postgresql espeak-ng)
[ "${1:-}" = --with-browser ] && pkgs+=(chromium nodejs npm)

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" = 0 ] || sudo=sudo
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
# Debian starts the distribution's own cluster; ActionPool uses a private one (db/cluster.sh).
