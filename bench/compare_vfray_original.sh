#!/usr/bin/env bash
# Side-by-side speed of `vrw vfray` (one thread) and the original VF-Ray CPU code (GPLv3, idvr/vfray;
# single-threaded): same mesh, view, image size and transfer function, runs interleaved
# (original, vrw, original, vrw, ...) so machine noise hits both; each figure is the minimum over rounds.
#
# Usage: bench/compare_vfray_original.sh ORIGINAL_BUILD_DIR [ROUNDS] [SIZES] [MESHES]
#   ORIGINAL_BUILD_DIR: a checkout of the original's sources (outside this repository) built with
#   its own `make -f MakefileCPU` (vfRayCPU, 512x512, -O3 -ffast-math). Its main.cc fixes the image
#   size at 512 (#define WIDTH_RES / HEIGHT_RES); for another size N this script compiles
#   vfRayCPU_N there once, from a copy of main.cc with those two lines changed, with the same flags.
#   Nothing is fetched. SIZES default "512 1024"; MESHES default "bluntfin_q0density post_q4energy".
#
# The original takes no view: it renders ../tet_offs/NAME.off looking down -z. Both meshes come from
# structured grids, and down a grid axis half their faces are edge-on and the original's walk fails on
# almost every ray (an empty image), so both programs render the same mesh rotated by azimuth 30 and
# elevation 20 (written once into ORIGINAL_BUILD_DIR/tet_offs/, beside the original's own caches of
# connectivity and limits: its first run of a mesh builds them, minutes for Oxygen Post, untimed).
# bench/vfray_original_mesh.py gives vrw the original's view (zoom), its default TF (four colour
# bands at opacity 0.2) and its opacity unit (the max edge length).
#
# Timing: the original's figure is the sum of its kernels' "Processing time" (clock(): the visible
# faces, their projection and the ray casting; not the reading or the connectivity), vrw's is the
# frame's CPU time (its --repeat's median frame; the mesh reading and preprocessing are outside it):
# both process CPU time of one frame on one thread, which a shared machine disturbs less than wall.
# vrw's best wall frame is printed too.
#
# A timing counts only when the images agree; the PSNR of the two 8-bit images is printed beside it.
# Expected (measured at 512^2): about 49.5 dB on Blunt Fin and about 33 dB on Oxygen Post. Oxygen
# Post is not convex (the post is a hole in it): about 7,400 rays enter it twice, and the original
# keeps one segment per pixel (the visible face drawn last overwrites the pixel), which drops the front
# segment and leaves a dark streak beside the post; vrw composites both segments in depth order.
# Elsewhere the two differ by their integrals: the original looks colour up in a 256-entry table
# (floor(255 s)) and the partial pre-integration in a 512x512 psi table, composites each cell
# *under* what it has accumulated (accum = cell + (1 - alpha) accum while walking front to back:
# the same as "over" along a ray of one colour band, C (1 - prod(1 - a)), not across bands),
# truncates to 8 bits and has no early termination; vrw integrates a 4096-bin table exactly, front
# to back, and stops at opacity 0.99 (no ray reaches it with this TF: early_terminated_rays is 0).
source "$(dirname "$0")/common.sh"
orig="${1:?usage: $0 ORIGINAL_BUILD_DIR [ROUNDS] [SIZES] [MESHES]}"
orig="$(cd "$orig" && pwd)"
rounds="${2:-3}"
sizes="${3:-512 1024}"
meshes="${4:-bluntfin_q0density post_q4energy}"
az=30 el=20
helper="$here/bench/vfray_original_mesh.py"
[ -x "$orig/vfRayCPU" ] || { echo "compare_vfray_original: no vfRayCPU in $orig (build it with make -f MakefileCPU)"; exit 2; }
[ -x "$vrw" ] || { echo "compare_vfray_original: no vrw binary at $vrw (set VRW)"; exit 2; }
mkdir -p "$orig/tet_offs" "$orig/run"

binary() {  # the original built for an N x N image
  local n="$1"
  [ "$n" = 512 ] && { echo "$orig/vfRayCPU"; return; }
  if [ ! -x "$orig/vfRayCPU_$n" ]; then
    sed -e "s/^#define HEIGHT_RES .*/#define HEIGHT_RES $n/" -e "s/^#define WIDTH_RES .*/#define WIDTH_RES $n/" \
      "$orig/main.cc" >"$orig/main_$n.cc"
    (cd "$orig" && g++ -g -O3 -ffast-math -Wno-deprecated -I. -o "vfRayCPU_$n" "main_$n.cc" vfRayPreComp.cc \
      vfRayKernelCPU.cc) >&2
  fi
  echo "$orig/vfRayCPU_$n"
}

for mesh in $meshes; do
  name="${mesh}_a${az}e${el}"
  off="$orig/tet_offs/$name.off"
  [ -f "$off" ] || /usr/bin/python3 "$helper" prep "$data/tetra/$mesh.off" "$off" --azimuth $az --elevation $el >/dev/null
  # The original's one-off preprocessing (connectivity, external faces, limits), cached beside the mesh.
  [ -f "$orig/tet_offs/$name.lmt" ] || (cd "$orig/run" && "$orig/vfRayCPU" "$name" >/dev/null)
  for n in $sizes; do
    bin="$(binary "$n")"
    read -r -a opts <<<"$(/usr/bin/python3 "$helper" prep "$data/tetra/$mesh.off" /dev/null --azimuth $az --elevation $el --size "$n")"
    o_cpu=() v_cpu=() v_wall=()
    for r in $(seq "$rounds"); do
      ms=$(cd "$orig/run" && "$bin" "$name" | awk '/Processing time/ {s += $(NF-1)} END {print s}')
      o_cpu+=("$(/usr/bin/python3 -c "print($ms / 1000)")")
      "$vrw" vfray "$off" --size "${n}x${n}" "${opts[@]}" --threads 1 --repeat 3 -q -o "$tmp/v.png" --stats "$tmp/v.json"
      v_cpu+=("$(/usr/bin/python3 -c "import json;print(json.load(open('$tmp/v.json'))['stats']['cpu_seconds'])")")
      v_wall+=("$(best_frame "$tmp/v.json")")
    done
    o=$(printf '%s\n' "${o_cpu[@]}" | best); c=$(printf '%s\n' "${v_cpu[@]}" | best); w=$(printf '%s\n' "${v_wall[@]}" | best)
    psnr=$(/usr/bin/python3 "$helper" psnr "$orig/run/${name}_cpu_img.ppm" "$tmp/v.png")
    cells=$(/usr/bin/python3 -c "import json;print(json.load(open('$tmp/v.json'))['stats']['cells_integrated'])")
    # Below 30 dB the images do not agree (a wrong view or TF), and the timing does not count.
    /usr/bin/python3 -c "print('%s %d^2 1 thread: original %.3f s CPU | vrw %.3f s CPU (%.3f s wall) | original/vrw %.2fx | vrw %.1f M cells/s CPU | PSNR %s dB%s' % ('$mesh', $n, $o, $c, $w, $o / $c, $cells / $c / 1e6, '$psnr', '' if $psnr >= 30 else ' IMAGES DISAGREE: timing void'))"
  done
done
