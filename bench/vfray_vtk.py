#!/usr/bin/python3
"""Side-by-side speed of VF-Ray (`vrw vfray`) and VTK 9.1's
vtkUnstructuredGridVolumeRayCastMapper on the same mesh, view, image size,
thread count and transfer function, in one run on this machine.

Run with Debian's python3-vtk9 under a virtual X server:
  xvfb-run -a /usr/bin/python3 bench/vfray_vtk.py --vrw build-vfray/vrw \
      --mesh ../shared/data/tetra/bluntfin_q0density.off --size 512 --threads 1

Both renderers get the "ramp" transfer function over the scalar's min:max,
opacity per the mesh's mean cell edge length (what `vrw vfray` uses by
default and VTK calls the scalar opacity unit distance), VTK's own orthographic
camera (vrw's azimuth/elevation are vtkCamera's) spanning the bounding-box
diagonal / zoom, and VTK's homogeneous ray integrator (see run_vtk). The PSNR
between the two images is printed beside the timing. VTK's first render includes its preprocessing; the timed
renders are the following ones (each after marking the volume modified).
Our time is `vrw vfray --repeat`'s best frame (its preprocessing is reported
apart). With --rounds N the two sides take turns N times (vrw, VTK, vrw, ...),
so a slow spell of the machine hits both; each side's figure is its best over
all rounds. Both sides' CPU times are printed too (VTK: the process CPU time of a
render, all threads; vrw: its frame's), and their ratio, which a shared machine
disturbs less than the wall-time ratio. Peak memory: the VTK process's peak RSS growth from just before
the mesh is built; vrw reports the bytes of its data structures and its peak
RSS growth from before the mesh is read.
"""
import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time


def read_off(path):
    with open(path) as f:
        nv, nt = (int(x) for x in f.readline().split())
        pts = [tuple(float(x) for x in f.readline().split()) for _ in range(nv)]
        cells = [tuple(int(x) for x in f.readline().split()) for _ in range(nt)]
    return pts, cells


def rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def run_vtk(args, stats, between=lambda: None):
    import vtk
    base = rss_mib()
    t0 = time.perf_counter()
    if args.mesh.endswith(".off"):
        pts, cells = read_off(args.mesh)
        points = vtk.vtkPoints()
        points.SetNumberOfPoints(len(pts))
        scal = vtk.vtkFloatArray()
        scal.SetName("scalar")
        scal.SetNumberOfValues(len(pts))
        for i, p in enumerate(pts):
            points.SetPoint(i, p[0], p[1], p[2])
            scal.SetValue(i, p[3])
        grid = vtk.vtkUnstructuredGrid()
        grid.SetPoints(points)
        grid.Allocate(len(cells))
        for c in cells:
            grid.InsertNextCell(vtk.VTK_TETRA, 4, c)
        grid.GetPointData().SetScalars(scal)
        del pts, cells
    else:
        r = vtk.vtkUnstructuredGridReader()
        r.SetFileName(args.mesh)
        r.ReadAllScalarsOn()
        r.ReadAllFieldsOn()
        r.Update()
        grid = r.GetOutput()
        name = stats["mesh"]["scalar"].replace(" (magnitude)", "")
        arr = grid.GetPointData().GetArray(name)
        grid.GetPointData().SetScalars(arr)
    build_s = time.perf_counter() - t0
    lo, hi = stats["mesh"]["window"]
    unit = stats["mesh"]["unit_length"]
    opacity = vtk.vtkPiecewiseFunction()
    for x, a in ((0.0, 0.0), (0.15, 0.0), (1.0, 0.6)):  # the "ramp" preset
        opacity.AddPoint(lo + x * (hi - lo), a)
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.3, 0.3, 0.4)
    color.AddRGBPoint(hi, 1.0, 0.9, 0.8)
    prop = vtk.vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetColor(color)
    prop.SetScalarOpacityUnitDistance(unit)
    prop.ShadeOff()
    prop.SetInterpolationTypeToLinear()
    mapper = vtk.vtkUnstructuredGridVolumeRayCastMapper()
    mapper.SetInputData(grid)
    # VTK's default integrator here (pre-integration) and its linear ones glow where the
    # opacity is 0 (they show the colour of the transparent background: 18.5 dB against vrw
    # on Blunt Fin); the homogeneous integrator composites as vrw does (41.4 dB) in the same
    # time as the default, so the timing compares like with like.
    mapper.SetRayIntegrator(vtk.vtkUnstructuredGridHomogeneousRayIntegrator())
    mapper.SetNumberOfThreads(args.threads)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.SetBackground(0, 0, 0)
    ren.AddVolume(volume)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(args.size, args.size)
    win.AddRenderer(ren)
    bmin, bmax = stats["mesh"]["bbox_min"], stats["mesh"]["bbox_max"]
    centre = [(a + b) / 2 for a, b in zip(bmin, bmax)]
    diag = math.sqrt(sum((b - a) ** 2 for a, b in zip(bmin, bmax)))
    # vrw's camera is vtkCamera's: VTK's default position (+z, +y up), then Azimuth, Elevation.
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    cam.SetFocalPoint(*centre)
    cam.SetPosition(centre[0], centre[1], centre[2] + 2 * diag)
    cam.SetViewUp(0, 1, 0)
    cam.Azimuth(args.azimuth)
    cam.Elevation(args.elevation)
    cam.OrthogonalizeViewUp()
    cam.SetParallelScale(diag / args.zoom / 2)
    cam.SetClippingRange(0.5 * diag, 3.5 * diag)
    t0 = time.perf_counter()
    win.Render()
    first_s = time.perf_counter() - t0
    times, cpu = [], []
    for r in range(args.rounds):
        if r > 0:
            between()  # the other side's next round: the two interleave
        for _ in range(args.repeat):
            volume.Modified()
            mapper.Modified()
            t0, c0 = time.perf_counter(), time.process_time()
            win.Render()
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)  # all the process's threads: robust on a shared machine
    png = os.path.join(args.out, "vtk_%dx%d.png" % (args.size, args.size))
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.Update()
    wr = vtk.vtkPNGWriter()
    wr.SetFileName(png)
    wr.SetInputConnection(w2i.GetOutputPort())
    wr.Write()
    return {"build_seconds": build_s, "first_render_seconds": first_s, "render_seconds": times,
            "best_seconds": min(times), "render_cpu_seconds": cpu, "best_cpu_seconds": min(cpu),
            "peak_rss_growth_mib": rss_mib() - base, "image": png}


def run_vrw(args):
    img = os.path.join(args.out, "vfray_%dx%d.png" % (args.size, args.size))
    js = os.path.join(args.out, "vfray_%dx%d.json" % (args.size, args.size))
    cmd = [args.vrw, "vfray", args.mesh, "--size", "%dx%d" % (args.size, args.size), "--threads", str(args.threads),
           "--repeat", str(args.repeat), "--azimuth", str(args.azimuth), "--elevation", str(args.elevation),
           "--zoom", str(args.zoom), "-o", img, "--stats", js, "-q"]
    subprocess.run(cmd, check=True)
    with open(js) as f:
        return json.load(f), cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--vrw", required=True, help="path to the vrw binary")
    ap.add_argument("--mesh", required=True, help=".off or .vtk mesh")
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3, help="frames per round on each side")
    ap.add_argument("--rounds", type=int, default=1,
                    help="rounds, interleaved (vrw, VTK, vrw, VTK, ...); each side's best frame over all of them")
    ap.add_argument("--azimuth", type=float, default=0)
    ap.add_argument("--elevation", type=float, default=0)
    ap.add_argument("--zoom", type=float, default=1)
    ap.add_argument("--out", default=tempfile.gettempdir())
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args()
    if args.rounds < 1 or args.repeat < 1:
        sys.exit("vfray_vtk.py: --rounds and --repeat must be at least 1")
    ours, cmd = run_vrw(args)  # first: its stats give the window and unit length VTK must use
    rounds = [ours]
    theirs = run_vtk(args, ours, lambda: rounds.append(run_vrw(args)[0]))
    ours_best = min(min(r["seconds_all"]) for r in rounds)
    ours_cpu = min(r["stats"]["cpu_seconds"] for r in rounds)
    # A timing counts only when the images agree: the PSNR between the two is printed beside it.
    cmp = subprocess.run([args.vrw, "compare", "--json", ours["image"], theirs["image"]], capture_output=True, text=True)
    psnr = json.loads(cmp.stdout)["psnr_db"]
    mem = ours["memory"]
    row = {
        "mesh": os.path.basename(args.mesh), "size": args.size, "threads": args.threads,
        "view": [args.azimuth, args.elevation, args.zoom],
        "vfray_best_seconds": ours_best, "vfray_cpu_seconds": ours_cpu, "rounds": args.rounds,
        "vfray_preprocess_seconds": ours["mesh"]["preprocess_seconds"],
        "vfray_data_structures_mib": mem["data_structures_bytes"] / 2**20,
        "vfray_peak_rss_growth_mib": (mem["peak_rss_bytes"] - mem["rss_before_load_bytes"]) / 2**20,
        "vtk_best_seconds": theirs["best_seconds"], "vtk_first_render_seconds": theirs["first_render_seconds"],
        "vtk_peak_rss_growth_mib": theirs["peak_rss_growth_mib"],
        "speedup_vs_vtk": theirs["best_seconds"] / ours_best, "psnr_vrw_vs_vtk_db": psnr,
        "vtk_best_cpu_seconds": theirs["best_cpu_seconds"],
        "cpu_speedup_vs_vtk": theirs["best_cpu_seconds"] / ours_cpu,
        "vfray_command": " ".join(cmd), "images": [ours["image"], theirs["image"]],
    }
    print("%-28s %5dx%-5d threads %d: VF-Ray %.3f s (CPU %.3f s, %.1f MiB structures, %.1f MiB RSS growth), "
          "VTK %.3f s (CPU %.3f s, first %.3f s, %.1f MiB RSS growth): %.1fx faster (CPU %.1fx), images %.1f dB apart"
          % (row["mesh"], args.size, args.size, args.threads, ours_best, row["vfray_cpu_seconds"],
             row["vfray_data_structures_mib"], row["vfray_peak_rss_growth_mib"], row["vtk_best_seconds"],
             row["vtk_best_cpu_seconds"], row["vtk_first_render_seconds"], row["vtk_peak_rss_growth_mib"],
             row["speedup_vs_vtk"], row["cpu_speedup_vs_vtk"], psnr))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(row, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
