#!/usr/bin/env bash
# Installs the Debian 12 packages rockcut needs, only those missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config git libtomlplusplus-dev libcli11-dev
      nlohmann-json3-dev libhdf5-dev libosmesa6-dev libpng-dev libfreetype-dev
      fonts-dejavu-core libgtest-dev libbenchmark-dev ffmpeg python3-h5py parallel
      clang-14 libclang-rt-14-dev  # tests/fuzz (libFuzzer), the asan preset
      libomp-14-dev                # OpenMP for clang (the asan preset)
      clang-format-14)             # the format check of .ci/run
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "rockcut: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
