#!/usr/bin/env bash
# A private PostgreSQL cluster in a data directory under the checkout (SPEC §7).
#   db/cluster.sh start [DIR]   initdb if needed, start on a free loopback port, create database
#                               "actionpool"; prints the connection URL (also written to DIR/url)
#   db/cluster.sh stop  [DIR]   fast shutdown
#   db/cluster.sh url   [DIR]   print the URL of a running cluster
#   db/cluster.sh status [DIR]
# DIR defaults to <checkout>/var/pg. As root, initdb/pg_ctl run as the `postgres` user.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
cmd=${1:-}
dir=${2:-$root/var/pg}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
data=$dir/data
log=$dir/server.log

die() { echo "db/cluster.sh: $*" >&2; exit 1; }

pgbin=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
[ -n "$pgbin" ] && [ -x "$pgbin/initdb" ] || die "PostgreSQL server binaries not found under /usr/lib/postgresql (apt-get install postgresql)"

as_pg() {
  if [ "$(id -u)" = 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi
}

# The postgres user must be able to reach the data directory: give search (x) permission to
# the ancestors that lack it, e.g. a 0700 temporary folder that holds a fresh clone.
grant_path() {
  [ "$(id -u)" = 0 ] || return 0
  local p=$dir
  while [ "$p" != / ]; do
    if ! runuser -u postgres -- test -x "$p" 2>/dev/null; then chmod o+x "$p"; fi
    p=$(dirname "$p")
  done
  chown postgres:postgres "$dir"
}

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

running() { [ -f "$data/postmaster.pid" ] && as_pg "$pgbin/pg_ctl" -D "$data" status >/dev/null 2>&1; }

url() { echo "postgresql://postgres@127.0.0.1:$(cat "$dir/port")/actionpool"; }

# Two processes starting (or stopping) the same cluster at once would race on initdb and the
# port: serialise them on a lock file in DIR (the server itself must not inherit the lock: 9>&-).
lock() { exec 9>"$dir/.lock"; flock 9; }

case "$cmd" in
  start)
    lock
    grant_path
    if running; then url; exit 0; fi
    if [ ! -f "$data/PG_VERSION" ]; then
      as_pg "$pgbin/initdb" -D "$data" -U postgres --auth=trust --encoding=UTF8 --no-locale >"$dir/initdb.log" 2>&1 \
        || die "initdb failed, see $dir/initdb.log"
    fi
    rm -f "$data/postmaster.pid"
    # Clients connect over TCP (see url); the Unix socket is a convenience for psql. Its path is
    # limited to 107 bytes, so a deep DIR gets none rather than a server that cannot start.
    sockets="-k $dir"
    if [ $(( ${#dir} + 20 )) -gt 107 ]; then sockets="-c unix_socket_directories=''"; fi
    started=0
    # An existing data directory keeps its port, so running clients can reconnect after a
    # stop/start; only when that port is taken (or there is none yet) is a new one chosen.
    previous=""
    if [ -f "$dir/port" ]; then previous=$(tr -dc 0-9 <"$dir/port"); fi
    for attempt in $(seq 1 20); do
      if [ "$attempt" = 1 ] && [ -n "$previous" ]; then
        port=$previous
      else
        port=$(( 20000 + (RANDOM * 32768 + RANDOM + $$) % 40000 ))
      fi
      port_free "$port" || continue
      if as_pg "$pgbin/pg_ctl" -D "$data" -l "$log" -w -t 60 \
          -o "-c listen_addresses=127.0.0.1 -p $port $sockets -c fsync=on -c max_connections=200" start >/dev/null 2>&1 9>&-; then
        echo "$port" >"$dir/port"; started=1; break
      fi
    done
    [ "$started" = 1 ] || die "could not start PostgreSQL, see $log"
    as_pg "$pgbin/psql" -h 127.0.0.1 -p "$port" -U postgres -d postgres -qtAc \
      "SELECT 1 FROM pg_database WHERE datname='actionpool'" | grep -q 1 \
      || as_pg "$pgbin/createdb" -h 127.0.0.1 -p "$port" -U postgres actionpool
    url | tee "$dir/url"
    ;;
  stop)
    lock
    if running; then as_pg "$pgbin/pg_ctl" -D "$data" -m fast -w stop >/dev/null; fi
    ;;
  url)
    running || die "no cluster running in $data"
    url
    ;;
  status)
    if running; then echo "running: $(url)"; else echo "stopped"; exit 3; fi
    ;;
  *)
    echo "usage: db/cluster.sh start|stop|url|status [DIR]" >&2; exit 2 ;;
esac
