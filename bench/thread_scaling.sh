#!/usr/bin/env bash
# Thread scaling of every golden caster: the frame time at --threads 1 against --threads 2, on
# real data at 512x512. Rounds are interleaved (1 thread, 2 threads, next caster, ...) so machine
# noise hits both sides; each figure is the minimum over rounds of the caster's own frame time
# (the fastest of 5 frames). Run it on an idle machine: with another job on the
# second core the ratio measures the neighbour, not the caster (the script prints the load average
# before and after). The images at 1 and 2 threads are compared too: they must be identical.
# Before and after the runs it prints what build/core_share measures: how much a compute-bound and
# a memory-bound loop slow down when the second CPU runs one too. A VM's two vCPUs may share one
# core's units or its memory bandwidth with each other and with other guests (on this host the
# compute loop's slowdown was 1.5-1.6x at times and 1.0-1.1x at others, the memory loop's 1.0-1.36x),
# and then no caster can scale to 2x.
# Usage: bench/thread_scaling.sh [ROUNDS]
source "$(dirname "$0")/common.sh"
rounds="${1:-3}"
bonsai="$data/regular/bonsai_256x256x256_uint8.nhdr" engine="$data/regular/engine_256x256x128_uint8.nhdr"
view=(--size 512x512 --azimuth 30 --elevation 20)
declare -A cmd=(
  [render]="render $bonsai --step 0.5"
  [render-engine]="render $engine --step 0.5"
  [hybrid]="hybrid $bonsai"
  [hybrid-pre]="hybrid $bonsai --preclassified"
  [object-order]="object-order $engine"
  [vfray]="vfray $data/tetra/bluntfin_q0density.off"
)
order=(render render-engine hybrid hybrid-pre object-order vfray)
share() {
  [ -x "$here/build/core_share" ] && echo "core share $1: $("$here/build/core_share" 1)" || true
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
share before
declare -A t
for r in $(seq "$rounds"); do
  for c in "${order[@]}"; do
    for th in 1 2; do
      # shellcheck disable=SC2086
      "$vrw" ${cmd[$c]} "${view[@]}" --threads $th --repeat 5 -q -o "$tmp/$c.$th.png"
      t[$c.$th]+="$(best_frame "$tmp/$c.$th.json") "
    done
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
share after
for c in "${order[@]}"; do
  a=$(printf '%s\n' ${t[$c.1]} | best) b=$(printf '%s\n' ${t[$c.2]} | best)
  same=identical; "$vrw" compare "$tmp/$c.1.png" "$tmp/$c.2.png" >/dev/null || same=DIFFERENT
  # Beside the ratio of the bests, each round's own ratio (its 1- and 2-thread runs are adjacent
  # in time, so they share the machine's state): a spread across rounds is the host's, not the caster's.
  /usr/bin/python3 -c "
one, two = [float(v) for v in '${t[$c.1]}'.split()], [float(v) for v in '${t[$c.2]}'.split()]
rounds = ' '.join('%.2f' % (a / b) for a, b in zip(one, two))
print('%-13s 1 thread %.3f s, 2 threads %.3f s: %.2fx (rounds: %s; images %s)' % ('$c', $a, $b, $a / $b, rounds, '$same'))"
done
