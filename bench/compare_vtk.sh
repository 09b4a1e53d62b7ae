#!/usr/bin/env bash
# Side-by-side speed of the golden image-order caster against VTK 9.1's
# vtkFixedPointVolumeRayCastMapper: same volume, SIZE x SIZE (default 512), sample distance 0.5,
# "ramp" transfer function, orthographic, THREADS threads each (default 2), shaded and unshaded.
# Runs are interleaved (ours, VTK, ours, VTK, ...) so machine noise hits both;
# each figure is the minimum over rounds of a median of 3 renders after one untimed warm-up render
# on both sides (VTK's builds its encoded normals; vrw's its block ranges and gradient cache).
# Usage: bench/compare_vtk.sh [VOLUME.nhdr] [ROUNDS] [SIZE] [THREADS]   (needs python3-vtk9, xvfb)
source "$(dirname "$0")/common.sh"
vol="${1:-$data/regular/bonsai_256x256x256_uint8.nhdr}"
rounds="${2:-3}"
size="${3:-512}"
threads="${4:-2}"
for mode in shaded unshaded; do
  ours_fast=() ours_c4=() vtk=()
  load0=$(load)
  flag=""; shade=1
  [ "$mode" = unshaded ] && flag="--no-shading" && shade=0
  for r in $(seq "$rounds"); do
    "$vrw" render "$vol" --size ${size}x${size} --step 0.5 --tf ramp --threads $threads --repeat 4 $flag --gradient fast -q -o "$tmp/f.png"
    ours_fast+=("$(warm_median "$tmp/f.json")")
    "$vrw" render "$vol" --size ${size}x${size} --step 0.5 --tf ramp --threads $threads --repeat 4 $flag --gradient central4 -q -o "$tmp/c.png"
    ours_c4+=("$(warm_median "$tmp/c.json")")
    vtk+=("$(xvfb-run -a /usr/bin/python3 "$here/bench/vtk_image_order.py" "$vol" --size $size --step 0.5 --shade $shade --threads $threads \
             --repeat 3 --out "$tmp/v.png" 2>/dev/null | tail -1 | /usr/bin/python3 -c "import json,sys;print(json.load(sys.stdin)['seconds'])")")
  done
  f=$(printf '%s\n' "${ours_fast[@]}" | best); c=$(printf '%s\n' "${ours_c4[@]}" | best); v=$(printf '%s\n' "${vtk[@]}" | best)
  # A timing counts only when the images agree: the PSNR of vrw (central4) against VTK is printed
  # beside it. Unshaded they agree (about 38 dB on bonsai); shaded, the lighting models differ
  # (VTK's headlight on encoded normals against vrw's point lights), so the shaded PSNR is lower.
  psnr=$( ("$vrw" compare --json "$tmp/c.png" "$tmp/v.png" || true) | /usr/bin/python3 -c "import json,sys;print('%.1f' % json.load(sys.stdin)['psnr_db'])")
  /usr/bin/python3 -c "print('$(basename "$vol" .nhdr) ${size}^2 ${threads}T %-9s vtk %.3f s | vrw fast %.3f s (%.2fx) | vrw central4 %.3f s (%.2fx) | PSNR vrw vs vtk %s dB | load %s -> %s' % ('$mode', $v, $f, $v/$f, $c, $v/$c, '$psnr', '$load0', '$(load)'))"
done
