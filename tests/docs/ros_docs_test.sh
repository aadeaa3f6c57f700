#!/usr/bin/env bash
# Runs every ```sh block of docs/ros.md in order, as one script, from the source folder, on a
# master of its own (a free port): the ROS guide's commands must work as written. Stops what the
# guide started if it fails half-way. Usage: ros_docs_test.sh BIN_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
# shellcheck source=tests/docs/sh_blocks.sh
source tests/docs/sh_blocks.sh
bin=$(cd "$1" && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/imaginav_ros_docs_XXXXXX")
script="$scratch/ros.sh"
blocks=$(sh_blocks docs/ros.md 4 "$script")
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
cleanup() {
  pkill -f -- "-p $port" 2>/dev/null || true  # the guide's master, if the guide stopped early
  pkill -f -- "$scratch" 2>/dev/null || true
  rm -rf "$scratch"
}
trap cleanup EXIT
T="$scratch/t" B="$bin" ROS_PORT=$port ROS_HOME="$scratch/roshome" bash -euo pipefail "$script"
# What the guide says the reader will find.
for f in p2.bag episode/episode.csv imagination.txt scan.yaml imagine/result.pgm launch.log; do
  [[ -s "$scratch/t/$f" ]] || { echo "ros_docs_test: $f missing" >&2; exit 1; }
done
grep -q "width: 60" "$scratch/t/imagination.txt" || {
  echo "ros_docs_test: the echoed imagination is not a 60 x 60 window" >&2
  exit 1
}
echo "ros_docs_test: $blocks blocks ran"
