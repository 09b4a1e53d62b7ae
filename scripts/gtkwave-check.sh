#!/usr/bin/env bash
# Opens a waveform with its GTKWave save file in the real viewer, headless (xvfb), and fails
# when a signal the save file names is not displayed (renamed or missing in the dump).
#   scripts/gtkwave-check.sh WAVE.vcd|.fst SAVE.gtkw
# Exit: 0 every saved signal shown, 1 some missing (listed), 2 usage, 77 gtkwave/xvfb-run absent.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 WAVE SAVE.gtkw" >&2; exit 2; }
wave=$1 save=$2
for t in gtkwave xvfb-run; do command -v "$t" >/dev/null || { echo "$t is not installed (apt-get install gtkwave xvfb xauth)" >&2; exit 77; }; done
[ -s "$wave" ] || { echo "no waveform at $wave" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/list.tcl" <<'TCL'
set out [open $::env(VRW_GTKW_OUT) w]
foreach s [gtkwave::getDisplayedSignals] { puts $out $s }
close $out
gtkwave::/File/Quit
TCL
VRW_GTKW_OUT="$work/shown" timeout 120 xvfb-run -a gtkwave -S "$work/list.tcl" "$wave" "$save" >"$work/log" 2>&1 || {
  echo "gtkwave failed on $wave with $save:" >&2; tail -5 "$work/log" >&2; exit 1; }
# Signal lines of a save file: anything that is not a directive, flag, comment or group name.
grep -v -E '^(\[|@|\*|-|$)' "$save" | sort -u > "$work/want"
sort -u "$work/shown" > "$work/got"
missing=$(comm -23 "$work/want" "$work/got")
if [ -n "$missing" ]; then
  echo "$(echo "$missing" | wc -l) signal(s) of $save not shown by gtkwave for $wave:" >&2
  echo "$missing" >&2
  exit 1
fi
echo "gtkwave shows all $(wc -l < "$work/want") signals of $save"
