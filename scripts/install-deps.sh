#!/usr/bin/env bash
# Installs the Debian 12 packages the build and tests need (run as root).
# Skips apt entirely when everything is already installed.
set -euo pipefail
pkgs=(cmake g++ make pkg-config zlib1g-dev libsystemc-dev libgtest-dev libgmock-dev libopenimageio-dev
      libteem-dev libcli11-dev nlohmann-json3-dev libbenchmark-dev libpng-dev
      clang libclang-rt-14-dev  # clang and its runtimes: the fuzz targets (scripts/fuzz.sh, libFuzzer)
      gtkwave xvfb xauth  # gtkwave: the waveform tests open every save file in the real viewer
      python3-matplotlib  # scripts/plot.py: the sweep plots (vrw sweep, tests/sweep)
      python3-vtk9  # tests/foundation/vtk_views.py: our camera against VTK's; bench/ side-by-side scripts
      chromium  # tests/sweep/browser_report.py: the sweep report in a real headless browser
      slurm-wlm munge parallel)  # tests/sweep/cluster_slurm.sh: vrw sweep on a one-node Slurm cluster
missing=()
for p in "${pkgs[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
