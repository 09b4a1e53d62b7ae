# Sourced by the side-by-side scripts: the repository root, the vrw binary ($VRW or build/vrw),
# the shared datasets ($VRW_DATA or ../shared/data), a scratch folder removed on exit, and
# "best": the minimum of the numbers on stdin, "load": the 1-minute load average, printed beside a
# figure (the runs themselves load about 2 cores; well above that, other work took cores from both).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
vrw="${VRW:-$here/build/vrw}"
data="${VRW_DATA:-$here/../shared/data}"
[ -d "$data/regular" ] || data=/work/shared/data
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
best() { sort -g | head -1; }
load() { cut -d" " -f1 /proc/loadavg; }
