#!/usr/bin/python3
"""A/B speed of two `vrw vfray` binaries, interleaved, on one machine.

  bench/vfray_ab.py --a old/vrw --b build-vfray/vrw --mesh M.off --size 512 --threads 1 --rounds 5

Each round runs A then B (then B then A, alternating) with `--repeat`; the
figure per binary is the minimum over rounds of its best frame (wall) and of
its frame CPU time. Also checks that both write bit-identical float images.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def run(binary, args, tag):
    out = os.path.join(args.out, "ab_%s.exr" % tag)
    js = os.path.join(args.out, "ab_%s.json" % tag)
    cmd = [binary, "vfray", args.mesh, "--size", "%dx%d" % (args.size, args.size), "--threads", str(args.threads),
           "--repeat", str(args.repeat), "-o", out, "--stats", js, "-q"] + args.extra
    subprocess.run(cmd, check=True)
    with open(js) as f:
        j = json.load(f)
    return min(j["seconds_all"]), j["stats"]["cpu_seconds"], j, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--a", required=True)
    ap.add_argument("--b", required=True)
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", default=tempfile.gettempdir())
    ap.add_argument("extra", nargs="*", help="more vrw vfray options (after --)")
    args = ap.parse_args()
    best = {"a": [1e9, 1e9], "b": [1e9, 1e9]}
    imgs = {}
    for r in range(args.rounds):
        for tag in (("a", "b") if r % 2 == 0 else ("b", "a")):
            wall, cpu, j, img = run(getattr(args, tag), args, tag)
            best[tag] = [min(best[tag][0], wall), min(best[tag][1], cpu)]
            imgs[tag] = (img, j["memory"]["data_structures_bytes"])
    # EXR headers differ run to run; compare the pixels.
    cmp = subprocess.run([args.b, "compare", imgs["a"][0], imgs["b"][0]], capture_output=True, text=True)
    same = cmp.returncode == 0
    print("%s %dx%d threads %d: A %.3f s wall %.3f s CPU | B %.3f s wall %.3f s CPU | B/A wall %.2f CPU %.2f | "
          "structures A %.2f MiB B %.2f MiB | images %s"
          % (os.path.basename(args.mesh), args.size, args.size, args.threads, best["a"][0], best["a"][1], best["b"][0],
             best["b"][1], best["b"][0] / best["a"][0], best["b"][1] / best["a"][1], imgs["a"][1] / 2**20,
             imgs["b"][1] / 2**20, "bit-identical" if same else "DIFFER"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
