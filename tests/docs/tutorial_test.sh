#!/usr/bin/env bash
# Runs every ```sh block of docs/tutorial.md in order, as one script, from the source folder:
# the tutorial's commands must work as written. Usage: tutorial_test.sh BIN_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
# shellcheck source=tests/docs/sh_blocks.sh
source tests/docs/sh_blocks.sh
bin=$(cd "$1" && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/imaginav_tutorial_XXXXXX")
trap 'rm -rf "$scratch"' EXIT
script="$scratch/tutorial.sh"
blocks=$(sh_blocks docs/tutorial.md 5 "$script")
T="$scratch/t" B="$bin" bash -euo pipefail "$script"
# What the tutorial says the reader will find.
for f in render/map.png none/episode.csv oracle/trajectory.png models/tiny.pt models/tiny.yaml \
  tiny/episode.csv run1/summary.md run1/stats.csv run1/figures/paths_myroom.png run2/episodes.csv; do
  [[ -s "$scratch/t/$f" ]] || { echo "tutorial_test: $f missing" >&2; exit 1; }
done
under_none=$(awk -F, 'NR == 2 {print $11}' "$scratch/t/none/episode.csv")
under_oracle=$(awk -F, 'NR == 2 {print $11}' "$scratch/t/oracle/episode.csv")
awk -v n="$under_none" -v o="$under_oracle" 'BEGIN {exit !(n > 0.05 && o == 0)}' || {
  echo "tutorial_test: none should drive under the table ($under_none), oracle not ($under_oracle)" >&2
  exit 1
}
echo "tutorial_test: $blocks blocks ran"
