#!/usr/bin/env bash
# Installs the Debian packages sortcell needs, only those missing. Idempotent.
# As root it runs apt-get; otherwise it prints the one command to run.
# Usage: scripts/install-deps.sh [bench] [fuzz]: the build and the tests need
# only the base list; bench/run.sh and tools/fuzz.sh add their own groups.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  libpcl-dev libeigen3-dev libnanoflann-dev libboost-dev libboost-filesystem-dev
  libyaml-cpp-dev libspdlog-dev libfmt-dev doctest-dev libcli11-dev
  libpugixml-dev nlohmann-json3-dev libpng-dev
  liborocos-kdl-dev liburdfdom-dev liburdfdom-headers-dev
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us
  libespeak-ng-dev espeak-ng can-utils
  libpulse-dev flite
  libopencv-dev
  python3-numpy python3-pil python3-scipy
)
for group in "$@"; do
  case "$group" in
    bench) PACKAGES+=(python3-matplotlib python3-yaml python3-open3d) ;;
    fuzz) PACKAGES+=(clang-14 libfuzzer-14-dev) ;;
    *) echo "install-deps.sh: unknown group '$group' (expected bench or fuzz)" >&2; exit 1 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "sortcell needs these Debian packages; run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi
echo "installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
