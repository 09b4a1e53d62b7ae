#!/usr/bin/python3
"""vrw's view convention against VTK's own camera, with no flip or rotation in between.

Writes a small asymmetric, anisotropic volume (three bars of different values along +x, +y
and +z from one corner, and a ball in the far corner), renders it with `vrw render` (MIP,
unshaded) and with VTK 9's vtkFixedPointVolumeRayCastMapper through a vtkCamera placed by
vtkCamera::Azimuth and vtkCamera::Elevation from VTK's default position, for a set of
views (orthographic and perspective, default and tilted view-up), and requires for every
view that the two images correlate (normalised cross-correlation >= MIN_NCC) and that the
match is clearly better than against the VTK image flipped or rotated (by MARGIN), so an
upside-down or mirrored convention fails. A tolerance, not bit equality: the two renderers
sample and interpolate differently at the edges of the bars.

Usage: xvfb-run -a /usr/bin/python3 vtk_views.py VRW WORKDIR   (exit 77: no VTK, skipped)
"""
import os
import subprocess
import sys

try:
    import numpy as np
    import vtk
    from vtk.util import numpy_support
except ImportError:
    print("vtk_views.py: python3-vtk9 is not installed; skipped")
    sys.exit(77)

MIN_NCC = 0.9
MARGIN = 0.1
SIZE = 96
vrw, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)

# The volume, x fastest; index (i, j, k) sits at (i*sx, j*sy, k*sz) in both tools.
nx, ny, nz = 40, 32, 24
spacing = (1.0, 1.25, 1.5)
vol = np.zeros((nz, ny, nx), np.uint8)
vol[4:9, 4:9, 4:31] = 200   # along +x
vol[4:9, 4:27, 4:9] = 120   # along +y
vol[4:21, 4:9, 4:9] = 255   # along +z
k, j, i = np.mgrid[0:nz, 0:ny, 0:nx]
vol[(i - 31) ** 2 + (j - 24) ** 2 + (k - 17) ** 2 <= 16] = 160
path = os.path.join(work, "asym.nrrd")
with open(path, "wb") as f:
    f.write(("NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\nspacings: %g %g %g\nencoding: raw\n\n"
             % (nx, ny, nz, *spacing)).encode())
    f.write(vol.tobytes())

img = vtk.vtkImageData()
img.SetDimensions(nx, ny, nz)
img.SetSpacing(*spacing)
arr = numpy_support.numpy_to_vtk(vol.ravel(), deep=True, array_type=vtk.VTK_UNSIGNED_CHAR)
img.GetPointData().SetScalars(arr)
ext = [(n - 1) * s for n, s in zip((nx, ny, nz), spacing)]
centre = [e / 2 for e in ext]
diag = float(np.sqrt(sum(e * e for e in ext)))

otf = vtk.vtkPiecewiseFunction()
otf.AddPoint(0, 1.0)
otf.AddPoint(255, 1.0)
ctf = vtk.vtkColorTransferFunction()
ctf.AddRGBPoint(0, 0, 0, 0)
ctf.AddRGBPoint(255, 1, 1, 1)
prop = vtk.vtkVolumeProperty()
prop.SetScalarOpacity(otf)
prop.SetColor(ctf)
prop.SetInterpolationTypeToLinear()
prop.ShadeOff()
mapper = vtk.vtkFixedPointVolumeRayCastMapper()
mapper.SetInputData(img)
mapper.SetBlendModeToMaximumIntensity()
mapper.SetAutoAdjustSampleDistances(0)
mapper.SetSampleDistance(0.5 * min(spacing))
volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
ren = vtk.vtkRenderer()
ren.AddVolume(volume)
ren.SetBackground(0, 0, 0)
win = vtk.vtkRenderWindow()
win.SetOffScreenRendering(1)
win.AddRenderer(ren)
win.SetSize(SIZE, SIZE)


def vtk_image(az, el, up, perspective, distance):
    cam = vtk.vtkCamera()
    # VTK's default position is on +z of the focal point; with a view-up along z, ParaView's
    # "+Y" view (from -y). Then VTK's own Azimuth and Elevation.
    u = np.array(up, float) / np.linalg.norm(up)
    back = np.array([0.0, 0.0, 1.0]) - u * u[2]
    back = np.array([0.0, -1.0, 0.0]) if np.linalg.norm(back) < 1e-6 else back / np.linalg.norm(back)
    dist = distance * diag if perspective else 2 * diag
    cam.SetFocalPoint(*centre)
    cam.SetPosition(*(np.array(centre) + back * dist))
    cam.SetViewUp(*u)
    cam.Azimuth(az)
    cam.Elevation(el)
    cam.OrthogonalizeViewUp()
    if perspective:
        cam.ParallelProjectionOff()
        cam.SetViewAngle(2 * np.degrees(np.arctan((diag / 2) / dist)))
    else:
        cam.ParallelProjectionOn()
        cam.SetParallelScale(diag / 2)  # vrw: the diagonal across the image
    cam.SetClippingRange(0.01 * diag, 4 * diag)
    ren.SetActiveCamera(cam)
    win.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    return to_gray(grab.GetOutput())


def to_gray(data):
    """Luminance, rows as VTK stores them (row 0 at the bottom), for both sources alike."""
    w, h, _ = data.GetDimensions()
    a = numpy_support.vtk_to_numpy(data.GetPointData().GetScalars()).reshape(h, w, -1).astype(float)
    return a[:, :, :3].mean(axis=2)


def vrw_image(az, el, up, perspective, distance, out):
    cmd = [vrw, "render", path, "--projection", "mip", "--no-shading", "--opacity", "0:1,255:1",
           "--color", "0:0:0:0,255:1:1:1", "--step", "0.5", "--size", "%dx%d" % (SIZE, SIZE),
           "--azimuth", str(az), "--elevation", str(el), "--view-up", "%g,%g,%g" % tuple(up), "-q", "-o", out]
    if perspective:
        cmd += ["--perspective", "--distance", str(distance)]
    subprocess.run(cmd, check=True)
    r = vtk.vtkPNGReader()
    r.SetFileName(out)
    r.Update()
    return to_gray(r.GetOutput())


def ncc(a, b):
    a = a - a.mean()
    b = b - b.mean()
    d = np.sqrt((a * a).sum() * (b * b).sum())
    return float((a * b).sum() / d) if d > 0 else 0.0


views = [  # azimuth, elevation, view-up, perspective, distance
    (0, 0, (0, 1, 0), False, 2), (30, 20, (0, 1, 0), False, 2), (-70, 15, (0, 1, 0), False, 2),
    (120, -30, (0, 1, 0), False, 2), (200, 45, (0, 1, 0), False, 2), (90, 0, (0, 1, 0), False, 2),
    (40, 10, (0, 0, 1), False, 2), (-25, 30, (1, 1, 0), False, 2), (35, 25, (0, 1, 0), True, 1.5),
]
failed = 0
for n, (az, el, up, persp, dist) in enumerate(views):
    ours = vrw_image(az, el, up, persp, dist, os.path.join(work, "vrw_%d.png" % n))
    theirs = vtk_image(az, el, up, persp, dist)
    same = ncc(ours, theirs)
    others = {"flipped vertically": ncc(ours, theirs[::-1, :]), "mirrored": ncc(ours, theirs[:, ::-1]),
              "rotated 180": ncc(ours, theirs[::-1, ::-1])}
    worst = max(others, key=others.get)
    ok = same >= MIN_NCC and same - others[worst] >= MARGIN
    failed += not ok
    print("%s az %4g el %4g up %-9s %s: ncc %.3f (best other: %s %.3f)"
          % ("ok  " if ok else "FAIL", az, el, "%g,%g,%g" % up, "persp" if persp else "ortho", same, worst,
             others[worst]))
sys.exit(1 if failed else 0)
