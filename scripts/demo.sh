#!/usr/bin/env bash
# The main job on the built-in default: installs what is missing, builds, and
# renders Marschner-Lobb 64^3 with the golden image-order caster.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
build/vrw render gen:ml:64 --tf iso --azimuth 20 --elevation -50 --size 512x512 -o out/render.png
echo "image: $(pwd)/out/render.png   stats: $(pwd)/out/render.json"
