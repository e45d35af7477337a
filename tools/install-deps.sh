#!/usr/bin/env bash
# Installs the Debian 12 packages vic builds and tests with, if any is missing (needs root or sudo).
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config ccache binutils
  libeigen3-dev libsuitesparse-dev libopencv-dev libapriltag-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev pybind11-dev
  python3 python3-numpy python3-yaml python3-pytest
  python3-dev python3-venv chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "vic: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
