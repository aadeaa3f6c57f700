#!/usr/bin/env bash
# The result tables of README.md and docs/ are what scripts/docs.py makes from results/reference,
# and its check fails when a number in them is edited; README.md stays within 200 lines.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
/usr/bin/python3 "$src/scripts/docs.py" --check
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/docs" "$tmp/results"
cp "$src/README.md" "$tmp/"
cp "$src/docs/"*.md "$tmp/docs/"
cp -r "$src/results/reference" "$tmp/results/"
/usr/bin/python3 "$src/scripts/docs.py" --check --root "$tmp"
# Edit the first number of the first generated table's SPL row.
first=$(grep -n -m1 '^<!-- generated: navigation' "$tmp/README.md" | cut -d: -f1)
line=$(awk -v f="$first" 'NR > f && /^\| SPL \|/ { print NR; exit }' "$tmp/README.md")
sed -i "${line}s/| SPL | \([0-9]\)\./| SPL | 9./" "$tmp/README.md"
if /usr/bin/python3 "$src/scripts/docs.py" --check --root "$tmp" 2> "$tmp/err"; then
  echo "docs_test: an edited SPL passed the check" >&2
  exit 1
fi
grep -q "README.md line $line differs" "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
readme_lines=$(wc -l < "$src/README.md")
if [ "$readme_lines" -gt 200 ]; then
  echo "docs_test: README.md has $readme_lines lines, more than 200: move detail into docs/" >&2
  exit 1
fi
echo "docs_test: 3 passed, 0 failed"
