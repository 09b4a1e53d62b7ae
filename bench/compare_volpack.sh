#!/usr/bin/env bash
# Side-by-side speed of the golden hybrid caster (`vrw hybrid`, the Cube-3 golden: a
# shear-warp-style caster) against VolPack, Lacroute's shear-warp library (Debian
# libvolpack1-dev), through bench/volpack_render.c: bonsai 256^3 to 512x512, the "ramp" opacity,
# unshaded white, azimuth 30 / elevation 20. VolPack runs its three paths: raw (classifies every
# frame, as vrw does), raw with a min-max octree, and a pre-classified volume; vrw runs on one
# thread and on both, post-classified (its default) and with --preclassified (against VolPack's
# classified path; both classify once, outside the timed frames). Rounds are interleaved (vrw,
# VolPack, vrw, ...) so machine noise hits both; each figure is the minimum over rounds of the
# best of 3 frames (vrw: of 4, the first of which builds). The PSNR between vrw's and
# VolPack's images is printed beside the timing (33 dB on bonsai at 512x512, 22-24 dB at 128x128:
# the same picture - normalised cross-correlation 0.96-0.98 - with VolPack's bilinear slice
# resampling and 8-bit compositing against vrw's; a wrong view or TF gives below 15 dB).
# Usage: bench/compare_volpack.sh [ROUNDS]     (needs libvolpack1-dev and a C compiler)
source "$(dirname "$0")/common.sh"
rounds="${1:-3}"
nhdr="$data/regular/bonsai_256x256x256_uint8.nhdr" raw="$data/regular/bonsai_256x256x256_uint8.raw"
cc -O2 -o "$tmp/volpack_render" "$here/bench/volpack_render.c" -lvolpack -lm
size=512 az=30 el=20
# vrw's figure is its best frame (best_frame: the first, which classifies or builds the block
# ranges, is the slowest).
declare -A t
for r in $(seq "$rounds"); do
  for th in 1 2; do
    for pc in "" pc; do
      "$vrw" hybrid "$nhdr" --size ${size}x${size} --azimuth $az --elevation $el --tf ramp --no-shading \
        --color 0:1:1:1,255:1:1:1 --threads $th --repeat 4 -q -o "$tmp/vrw$pc$th.png" ${pc:+--preclassified}
      t[vrw$pc$th]+="$(best_frame "$tmp/vrw$pc$th.json") "
    done
  done
  for m in raw octree classified; do
    t[$m]+="$("$tmp/volpack_render" "$raw" 256 256 256 $size $az $el $m 3 "$tmp/$m.pgm" |
      /usr/bin/python3 -c "import json,sys;print(json.load(sys.stdin)['seconds'])") "
  done
done
psnr() { ("$vrw" compare --json "$1" "$2" || true) |
  /usr/bin/python3 -c "import json,sys;print('%.1f' % json.load(sys.stdin)['psnr_db'])"; }
v1=$(printf '%s\n' ${t[vrw1]} | best) v2=$(printf '%s\n' ${t[vrw2]} | best)
p1=$(printf '%s\n' ${t[vrwpc1]} | best) p2=$(printf '%s\n' ${t[vrwpc2]} | best)
echo "vrw hybrid: 1 thread $v1 s, 2 threads $v2 s; PSNR vrw vs VolPack raw $(psnr "$tmp/vrw1.png" "$tmp/raw.pgm") dB"
echo "vrw hybrid --preclassified: 1 thread $p1 s, 2 threads $p2 s; PSNR vs VolPack classified" \
  "$(psnr "$tmp/vrwpc1.png" "$tmp/classified.pgm") dB, vs vrw's post-classified $(psnr "$tmp/vrwpc1.png" "$tmp/vrw1.png") dB"
for m in raw octree classified; do
  b=$(printf '%s\n' ${t[$m]} | best)
  /usr/bin/python3 -c "print('VolPack %-10s %.4f s: vrw 1 thread %.2fx, 2 threads %.2fx its speed' % ('$m', $b, $b/$v1, $b/$v2))"
done
b=$(printf '%s\n' ${t[classified]} | best)
/usr/bin/python3 -c "print('VolPack classified %.4f s: vrw --preclassified 1 thread %.2fx, 2 threads %.2fx its speed' % ($b, $b/$p1, $b/$p2))"
