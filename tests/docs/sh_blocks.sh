# Sourced by the documentation tests. sh_blocks DOC MIN SCRIPT writes every ```sh block of DOC,
# in order, to SCRIPT and prints how many there are; it fails, saying so, with fewer than MIN.
sh_blocks() {
  awk '/^```sh$/ {on = 1; next} /^```$/ {on = 0; next} on {print}' "$1" > "$3"
  local blocks
  blocks=$(grep -c '^```sh$' "$1")
  if [[ $blocks -lt $2 || ! -s "$3" ]]; then
    echo "$(basename "$0" .sh): found $blocks sh blocks in $1, expected at least $2" >&2
    return 1
  fi
  echo "$blocks"
}
