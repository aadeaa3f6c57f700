#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build: usage scripts/fuzz.sh BUILD RUNS SECONDS
# [TARGET ...] (default: all eight). Each input is limited to FUZZ_INPUT_SECONDS (10 s) and every
# run to FUZZ_MEMORY_MB (2048 MB resident, and no single allocation above it): a slow or
# memory-hungry input is a finding like a crash.
# The seed corpus is made from the shipped files; findings land in BUILD/artifacts/<target>/ and
# belong in tests/fuzz/regressions/<target>/ once fixed. Prints executions per target.
set -euo pipefail
build=$1 runs=$2 seconds=$3
shift 3
targets=${*:-map experiment dataset model_info compare map_server flatland record}
input_seconds=${FUZZ_INPUT_SECONDS:-10} memory_mb=${FUZZ_MEMORY_MB:-2048}
cd "$(dirname "$0")/.."
corpus=$build/corpus
rm -rf "$corpus" && mkdir -p "$corpus"/{map,experiment,dataset,model_info,compare,map_server,flatland,record}
for m in maps/train/*.yaml maps/test/*.yaml; do
  { printf '\0'; cat "$m"; } > "$corpus/map/$(basename "$m")"
done
{ printf '\1'; cat maps/objects.yaml; } > "$corpus/map/objects.yaml"
cp experiments/*.yaml "$corpus/experiment/"
cp models/*.yaml "$corpus/model_info/"
"$build/bin/imaginav-dataset" --maps maps/test/scenario8.yaml --samples 2 --seed 1 \
  --out "$build/corpus-dataset" 2>/dev/null
cp "$build/corpus-dataset/dataset.bin" "$corpus/dataset/two.bin"
# compare: each file of the quick reference, behind the byte that picks it.
k=0
for f in episodes.csv stats.csv table_navigation.csv table_imagination.csv run.yaml; do
  { printf "\\$(printf '%03o' $k)"; cat "results/reference/quick/$f"; } > "$corpus/compare/$f"
  k=$((k + 1))
done
# map_server and flatland: a map as imaginav-render and imaginav-export write it.
"$build/bin/imaginav-render" --map maps/test/scenario8.yaml --out "$build/corpus-render" \
  2>/dev/null
{ printf '\0'; cat "$build/corpus-render/map.yaml"; } > "$corpus/map_server/map.yaml"
{ printf '\1'; cat "$build/corpus-render/map.pgm"; } > "$corpus/map_server/map.pgm"
"$build/bin/imaginav-export" flatland maps/test/scenario8.yaml --out "$build/corpus-flatland" \
  2>/dev/null
{ printf '\0'; cat "$build/corpus-flatland/map.world.yaml"; } > "$corpus/flatland/world.yaml"
for m in "$build"/corpus-flatland/models/*.yaml; do
  { printf '\1'; cat "$m"; } > "$corpus/flatland/$(basename "$m")"
done
# record: each file of a record that imaginav-navigate writes, behind the byte that picks it.
"$build/bin/imaginav-navigate" --map maps/test/scenario8.yaml --path p1 --agent none --timeout 3 \
  --record --out "$build/corpus-record" 2>/dev/null
k=0
for f in record.yaml cycles.csv band.csv plans.csv scans.csv imagination.csv events.csv fused.csv; do
  { printf "\\$(printf '%03o' $k)"; cat "$build/corpus-record/record/$f"; } > "$corpus/record/$f"
  k=$((k + 1))
done
status=0
for t in $targets; do
  mkdir -p "$build/artifacts/$t"
  echo "== fuzz_$t"
  if ! "$build/bin/fuzz_$t" -runs="$runs" -max_total_time="$seconds" -timeout="$input_seconds" \
      -rss_limit_mb="$memory_mb" -malloc_limit_mb="$memory_mb" \
      -artifact_prefix="$build/artifacts/$t/" "$corpus/$t" tests/fuzz/regressions/$t \
      2> "$build/fuzz_$t.log"; then
    status=1
    echo "fuzz_$t: FINDING, see $build/fuzz_$t.log and $build/artifacts/$t/"
  fi
  grep -E "^Done [0-9]+ runs" "$build/fuzz_$t.log" || tail -3 "$build/fuzz_$t.log"
done
exit $status
