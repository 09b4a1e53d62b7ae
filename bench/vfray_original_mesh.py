#!/usr/bin/python3
"""Helpers of bench/compare_vfray_original.sh (the original VF-Ray CPU code beside `vrw vfray`).

  prep MESH.off OUT.off --azimuth A --elevation E --size N
      Writes MESH rotated into the camera frame (x right, y up, +z toward the viewer) as OUT.off
      and prints the `vrw vfray` options that give the original's view and transfer function.
  psnr ORIGINAL.ppm VRW.png
      PSNR (dB, RGB in [0,1]) of the two images; the original's rows run bottom-up, so its
      image is flipped first.

Why a rotated file: the original's main() has no view parameter; it looks down -z at the mesh
normalised into [-1,1]. Both meshes here come from structured grids split into tetrahedra, and
looking straight down a grid axis puts half their faces edge-on; the original's walk then finds
no exit face on almost every ray (an empty image). So both programs get the same rotated mesh
and render it from their default view.
What the original does (its main.cc, vfRayPreComp.cc, vfRayKernelCPU.cc), and the vrw options
that match it:
* View: vertices centred on their bounding box and scaled by 1/h, h the largest half-extent;
  pixel i sits at -1 + 2i/(N-1), so its pitch is 2h/(N-1) world units. vrw's orthographic pitch
  is D/(zoom N), D the bounding-box diagonal: zoom = D (N-1) / (2 h N).
* Transfer function (its buildTF): colour index floor(255 s) of the normalised scalar s, four
  bands of 64 entries (red, yellow, cyan, blue), opacity 0.2 everywhere. vrw: colour points
  with steps at s = 64/255, 128/255, 192/255 (native units).
* Opacity: extinction tau = 0.2 per max edge length L (normalised units), i.e. per L h world
  units; vrw's tau is -ln(1 - a) per --unit-length: a = 1 - exp(-0.2), unit length L h.
"""
import argparse
import math
import sys

import numpy as np


def read_off(path):
    with open(path) as f:
        nv, nt = (int(x) for x in f.readline().split())
        data = np.loadtxt(f, max_rows=nv, dtype=np.float64, ndmin=2)
        tets = np.loadtxt(f, max_rows=nt, dtype=np.int64, ndmin=2)
    return data[:, :3], data[:, 3], tets


def rotation(azimuth, elevation):
    a, e = math.radians(azimuth), math.radians(elevation)
    ry = np.array([[math.cos(a), 0, -math.sin(a)], [0, 1, 0], [math.sin(a), 0, math.cos(a)]])
    rx = np.array([[1, 0, 0], [0, math.cos(e), -math.sin(e)], [0, math.sin(e), math.cos(e)]])
    return rx @ ry


def prep(args):
    xyz, s, tets = read_off(args.mesh)
    p = xyz @ rotation(args.azimuth, args.elevation).T
    with open(args.out, "w") as f:
        f.write("%d %d\n" % (len(p), len(tets)))
        np.savetxt(f, np.column_stack([p, s]), fmt="%.9g")
        np.savetxt(f, tets, fmt="%d")
    lo, hi = p.min(axis=0), p.max(axis=0)
    h = float(((hi - lo) / 2).max())
    diag = float(np.linalg.norm(hi - lo))
    # The original's max edge length, in its normalised units (its buildLmt).
    q = (p - (lo + hi) / 2) / h
    edges = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    max_edge = max(float(np.linalg.norm(q[tets[:, i]] - q[tets[:, j]], axis=1).max()) for i, j in edges)
    n = args.size
    zoom = diag * (n - 1) / (2 * h * n)
    smin, smax = float(s.min()), float(s.max())

    def native(t):
        return smin + (smax - smin) * t

    bands = [(1, 0, 0), (1, 1, 0), (0, 1, 1), (0, 0, 1)]
    eps = 1e-6
    pts = ["%.9g:%g:%g:%g" % ((native(0),) + bands[0])]
    for k in range(1, 4):
        pts.append("%.9g:%g:%g:%g" % ((native(64 * k / 255 - eps),) + bands[k - 1]))
        pts.append("%.9g:%g:%g:%g" % ((native(64 * k / 255),) + bands[k]))
    pts.append("%.9g:%g:%g:%g" % ((native(1),) + bands[3]))
    alpha = 1 - math.exp(-0.2)
    # --window: the TF's domain exactly as printed, so its end points lie inside it.
    print("--window %.9g:%.9g --zoom %.12g --unit-length %.12g --opacity %.9g:%.9g,%.9g:%.9g --color %s" %
          (smin, smax, zoom, max_edge * h, native(0), alpha, native(1), alpha, ",".join(pts)))


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    if parts[0] != b"P6" or int(parts[3]) != 255:
        raise SystemExit("vfray_original_mesh: %s is not an 8-bit P6 PPM" % path)
    w, h = int(parts[1]), int(parts[2])
    return np.frombuffer(parts[4][:w * h * 3], dtype=np.uint8).reshape(h, w, 3)


def psnr(args):
    from PIL import Image
    a = read_ppm(args.original)[::-1].astype(np.float64) / 255
    b = np.asarray(Image.open(args.vrw).convert("RGB"), dtype=np.float64) / 255
    if a.shape != b.shape:
        raise SystemExit("vfray_original_mesh: image sizes differ: %s vs %s" % (a.shape, b.shape))
    mse = float(((a - b)**2).mean())
    print("%.2f" % (99.0 if mse == 0 else 10 * math.log10(1 / mse)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("prep")
    a.add_argument("mesh")
    a.add_argument("out")
    a.add_argument("--azimuth", type=float, default=30)
    a.add_argument("--elevation", type=float, default=20)
    a.add_argument("--size", type=int, default=512)
    b = sub.add_parser("psnr")
    b.add_argument("original")
    b.add_argument("vrw")
    args = ap.parse_args()
    return prep(args) if args.cmd == "prep" else psnr(args)


if __name__ == "__main__":
    sys.exit(main())
