#!/usr/bin/env bash
# Side-by-side speed of the golden hybrid caster (`vrw hybrid`, the Cube-3 golden: a
# shear-warp-style caster) against VolPack, Lacroute's shear-warp library (Debian
# libvolpack1-dev), through bench/volpack_render.c: bonsai 256^3 to 512x512, the "ramp" opacity,
# unshaded white, azimuth 30 / elevation 20. VolPack runs its three paths: raw (classifies every
# frame, as vrw does), raw with a min-max octree, and a pre-classified volume; vrw runs on one
# thread and on both. Rounds are interleaved (vrw, VolPack, vrw, ...) so machine noise hits both;
# each figure is the minimum over rounds of the best of 3 frames. The PSNR between vrw's and
# VolPack's images is printed beside the timing (33 dB on bonsai at 512x512, 22-24 dB at 128x128:
# the same picture - normalised cross-correlation 0.96-0.98 - with VolPack's bilinear slice
# resampling and 8-bit compositing against vrw's; a wrong view or TF gives below 15 dB).
# Usage: bench/compare_volpack.sh [ROUNDS]     (needs libvolpack1-dev and a C compiler)
source "$(dirname "$0")/common.sh"
rounds="${1:-3}"
nhdr="$data/regular/bonsai_256x256x256_uint8.nhdr" raw="$data/regular/bonsai_256x256x256_uint8.raw"
cc -O2 -o "$tmp/volpack_render" "$here/bench/volpack_render.c" -lvolpack -lm
size=512 az=30 el=20
secs() { /usr/bin/python3 -c "import json,sys;print(json.load(open(sys.argv[1]))['stats']['seconds'])" "$1"; }
declare -A t
for r in $(seq "$rounds"); do
  for th in 1 2; do
    "$vrw" hybrid "$nhdr" --size ${size}x${size} --azimuth $az --elevation $el --tf ramp --no-shading \
      --color 0:1:1:1,255:1:1:1 --threads $th --repeat 3 -q -o "$tmp/vrw$th.png"
    t[vrw$th]+="$(secs "$tmp/vrw$th.json") "
  done
  for m in raw octree classified; do
    t[$m]+="$("$tmp/volpack_render" "$raw" 256 256 256 $size $az $el $m 3 "$tmp/$m.pgm" |
      /usr/bin/python3 -c "import json,sys;print(json.load(sys.stdin)['seconds'])") "
  done
done
v1=$(printf '%s\n' ${t[vrw1]} | best) v2=$(printf '%s\n' ${t[vrw2]} | best)
psnr=$( ("$vrw" compare --json "$tmp/vrw1.png" "$tmp/raw.pgm" || true) |
  /usr/bin/python3 -c "import json,sys;print('%.1f' % json.load(sys.stdin)['psnr_db'])")
echo "vrw hybrid: 1 thread $v1 s, 2 threads $v2 s; PSNR vrw vs VolPack $psnr dB"
for m in raw octree classified; do
  b=$(printf '%s\n' ${t[$m]} | best)
  /usr/bin/python3 -c "print('VolPack %-10s %.3f s: vrw 1 thread %.2fx, 2 threads %.2fx its speed' % ('$m', $b, $b/$v1, $b/$v2))"
done
