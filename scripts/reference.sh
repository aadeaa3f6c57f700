#!/usr/bin/env bash
# Refreshes results/reference/NAME from the finished run in results/NAME (make reference EXP=NAME).
# A full reference (one that holds report.html: paper, quick) takes the whole folder but the
# episode files; any other takes the tables, summary.md and run.yaml, and again the figures it
# held before (none for a new one). Writes into a temporary folder first, then swaps it in.
set -euo pipefail
name=$1
src=results/$name
ref=results/reference/$name
[ -f "experiments/$name.yaml" ] || { echo "reference: no experiments/$name.yaml" >&2; exit 2; }
[ -f "$src/summary.md" ] || { echo "reference: $src holds no finished run (make run EXP=$name)" >&2; exit 2; }
tmp=$(mktemp -d "results/reference/.$name.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
if [ -f "$ref/report.html" ]; then
  cp -r "$src"/. "$tmp"/
  rm -rf "$tmp/episodes" "$tmp/experiment.lock"
else
  cp "$src"/*.csv "$src/summary.md" "$src/run.yaml" "$tmp"/
  if [ -d "$ref/figures" ]; then
    mkdir -p "$tmp/figures"
    for f in "$ref"/figures/*; do cp "$src/figures/$(basename "$f")" "$tmp/figures/"; done
  fi
fi
rm -rf "$ref"
mv "$tmp" "$ref"
trap - EXIT
echo "reference: $ref from $src"
