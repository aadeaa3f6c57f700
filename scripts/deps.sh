#!/usr/bin/env bash
# Installs the Debian packages imaginav needs, only those missing. As root it runs apt-get;
# otherwise it prints the exact command and exits non-zero.
set -euo pipefail
PACKAGES=(build-essential cmake pkg-config ccache chromium
  libeigen3-dev libcgal-dev liboctomap-dev libdynamicedt3d-dev libceres-dev libopencv-dev
  libtorch-dev libopenblas0-pthread libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
  clang clang-format clang-tidy parallel gnuplot-nox python3)
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "deps: all ${#PACKAGES[@]} packages installed"
  exit 0
fi
cmd="apt-get install -y ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "deps: missing packages: ${missing[*]}" >&2
  echo "deps: run as root:  apt-get update && $cmd" >&2
  exit 1
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# shellcheck disable=SC2086
$cmd
