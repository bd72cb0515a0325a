#!/usr/bin/env bash
# Usage: package_test.sh BUILD_DIR
# Installs the build into a fresh prefix, builds tests/package/downstream against it with
# find_package(gymrpc), starts the installed gymrpc-server, and checks that the downstream
# programs play a Taxi episode on it (the client library) and train Q-learning on Taxi for a
# few hundred episodes (the RL library), writing the training's files.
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

mkdir "$scratch/taxi_run"
output=$("$scratch/downstream/train_taxi" "$target" "$scratch/taxi_run")
echo "$output"
[[ $output == "trained 300 episodes, "* ]]
# The header and a row per episode; the policies and checkpoint it saved.
[[ $(wc -l <"$scratch/taxi_run/episodes.csv") -eq 301 ]]
for file in policy best_policy checkpoint; do
  [[ -s $scratch/taxi_run/$file ]] || { echo "train_taxi wrote no $file" >&2; exit 1; }
done
kill -TERM "$server_pid"
wait "$server_pid"
server_pid=
