#!/usr/bin/env bash
# Runs every ```sh block of docs/pytorch.md in order, as one script, from the source folder: the
# PyTorch round trip must work as written. Usage: pytorch_docs_test.sh BIN_DIR
set -euo pipefail
cd "$(dirname "$0")/../.."
# shellcheck source=tests/docs/sh_blocks.sh
source tests/docs/sh_blocks.sh
bin=$(cd "$1" && pwd)
scratch=$(mktemp -d "${TMPDIR:-/tmp}/imaginav_pytorch_docs_XXXXXX")
trap 'rm -rf "$scratch"' EXIT
script="$scratch/pytorch.sh"
blocks=$(sh_blocks docs/pytorch.md 6 "$script")
T="$scratch/t" B="$bin" bash -euo pipefail "$script"
# What the page says the reader will find.
for f in data/dataset.npz unet60ext/state_dict.pt mine/state_dict.pt mine/meta.yaml \
  models/mine.pt models/mine.yaml beside/episodes.csv beside/report.html; do
  [[ -s "$scratch/t/$f" ]] || { echo "pytorch_docs_test: $f missing" >&2; exit 1; }
done
grep -q ",mine," "$scratch/t/beside/episodes.csv" || {
  echo "pytorch_docs_test: the experiment has no episode of the imported model" >&2
  exit 1
}
grep -q "trainer: python/train.py" "$scratch/t/models/mine.yaml" || {
  echo "pytorch_docs_test: the imported model lost its provenance" >&2
  exit 1
}
echo "pytorch_docs_test: $blocks blocks ran"
