#!/usr/bin/env bash
# Usage: package_test.sh BUILD_DIR
# Installs the build into a fresh prefix, builds tests/package/downstream against it with
# find_package(gymrpc), starts the installed gymrpc-server, and checks that the downstream
# program plays a Taxi episode on it.
set -euo pipefail
build=$(cd "$1" && pwd)
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
scratch=$(mktemp -d)
server_pid=
cleanup() {
  if [[ -n $server_pid ]]; then kill "$server_pid" 2>/dev/null || true; fi
  rm -rf "$scratch"
}
trap cleanup EXIT

cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$source_dir/tests/package/downstream" -B "$scratch/downstream" \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$scratch/downstream" -j "$(nproc)" >/dev/null

"$scratch/prefix/bin/gymrpc-server" --host=127.0.0.1 --port=0 >"$scratch/server.out" &
server_pid=$!
for _ in $(seq 300); do
  if grep -q "listening on" "$scratch/server.out"; then break; fi
  sleep 0.1
done
target=$(sed -n 's/^gymrpc-server listening on //p' "$scratch/server.out")
[[ -n $target ]] || { echo "the installed gymrpc-server did not start" >&2; exit 1; }

output=$("$scratch/downstream/play_taxi" "$target")
echo "$output"
# Cycling through the six actions from seed 42 never delivers: the time limit ends it.
[[ $output == "episode of 200 steps, return "* ]]
kill -TERM "$server_pid"
wait "$server_pid"
server_pid=
