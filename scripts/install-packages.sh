#!/usr/bin/env bash
# Installs the Debian packages isu needs, and those in ISU_EXTRA_PACKAGES, with apt-get: only
# the missing ones, so running it again does nothing.
set -euo pipefail
packages=(g++ cmake make libeigen3-dev libceres-dev libboost-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev zlib1g-dev libyaml-cpp-dev libnlopt-cxx-dev gnuplot-nox)
read -r -a extra <<< "${ISU_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# --list-missing: print what would be installed, install nothing.
if [ "${1:-}" = "--list-missing" ]; then
  echo "${missing[*]}"
  exit 0
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
