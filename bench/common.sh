# Sourced by the side-by-side scripts: the repository root, the vrw binary ($VRW or build/vrw),
# the shared datasets ($VRW_DATA or ../shared/data), a scratch folder removed on exit, and
# "best": the minimum of the numbers on stdin, "load": the 1-minute load average, printed beside a
# figure (the runs themselves load about 2 cores; well above that, other work took cores from both),
# and the two ways of reading a vrw stats JSON's frames, "best_frame" and "warm_median".
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
vrw="${VRW:-$here/build/vrw}"
data="${VRW_DATA:-$here/../shared/data}"
[ -d "$data/regular" ] || data=/work/shared/data
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
best() { sort -g | head -1; }
load() { cut -d" " -f1 /proc/loadavg; }
# The fastest of a vrw stats JSON's frames (the cold first frame is the slowest).
best_frame() { /usr/bin/python3 -c "import json,sys;print(min(json.load(open(sys.argv[1]))['seconds_all']))" "$1"; }
# The median of a vrw stats JSON's frames after the first (seconds_all is in frame order): the
# first frame is the cold one (it builds the block ranges, the uint8 copy and the gradient cache,
# and faults its memory in), as the peers' scripts render one untimed warm-up frame.
warm_median() { /usr/bin/python3 -c "import json,statistics,sys;print(statistics.median(json.load(open(sys.argv[1]))['seconds_all'][1:]))" "$1"; }
