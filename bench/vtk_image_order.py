#!/usr/bin/python3
"""Times VTK 9.1's vtkFixedPointVolumeRayCastMapper on a NRRD volume with the
same image size, sample distance, view and transfer function as `vrw render`
(preset "ramp"), so the two can be compared side by side in one run.

Usage (needs Debian python3-vtk9 and xvfb):
  xvfb-run -a /usr/bin/python3 bench/vtk_image_order.py VOLUME.nhdr (raw or gzip encoding) [--size 512] [--step 0.5]
        [--shade 0|1] [--repeat 5] [--out vtk.png]
Prints one JSON line: {"seconds": median render time, "samples_per_second": ...}.
"""
import argparse, json, math, statistics, sys, time

import vtk

ap = argparse.ArgumentParser()
ap.add_argument("volume")
ap.add_argument("--size", type=int, default=512)
ap.add_argument("--step", type=float, default=0.5)
ap.add_argument("--shade", type=int, default=1)
ap.add_argument("--repeat", type=int, default=5)
ap.add_argument("--out", default="")
ap.add_argument("--threads", type=int, default=2)
a = ap.parse_args()

# vtkNrrdReader fails on detached headers here, so read the NRRD header
# ourselves and hand the raw data to vtkImageReader2 (raw encoding only).
import os
hdr = {}
with open(a.volume, "rb") as f:
    for line in f:
        line = line.decode("latin-1").rstrip("\n")
        if not line or line.startswith("#") or line.startswith("NRRD"):
            if not line:
                break
            continue
        k, _, v = line.partition(":")
        hdr[k.strip()] = v.strip()
if hdr.get("encoding") not in ("raw", "gzip") or "data file" not in hdr:
    sys.exit("vtk_image_order.py: only detached raw or gzip NRRD volumes are supported")
data_file = os.path.join(os.path.dirname(a.volume), hdr["data file"])
if hdr["encoding"] == "gzip":  # vtkImageReader2 reads raw bytes: inflate into a temporary file
    import atexit, gzip, shutil, tempfile
    tmp = tempfile.NamedTemporaryFile(suffix=".raw", delete=False)
    atexit.register(os.unlink, tmp.name)
    with gzip.open(data_file, "rb") as src:
        shutil.copyfileobj(src, tmp)
    tmp.close()
    data_file = tmp.name
types = {"uint8": vtk.VTK_UNSIGNED_CHAR, "uchar": vtk.VTK_UNSIGNED_CHAR, "uint16": vtk.VTK_UNSIGNED_SHORT,
         "int16": vtk.VTK_SHORT, "short": vtk.VTK_SHORT, "float": vtk.VTK_FLOAT}
dims = [int(x) for x in hdr["sizes"].split()]
reader = vtk.vtkImageReader2()
reader.SetFileName(data_file)
reader.SetFileDimensionality(3)
reader.SetDataScalarType(types[hdr["type"]])
reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
reader.SetDataSpacing(*[float(x) for x in hdr.get("spacings", "1 1 1").split()])
reader.SetDataByteOrderToLittleEndian()
reader.SetNumberOfScalarComponents(1)
reader.SetFileLowerLeft(1)  # rows in file order: index y is world y, as vrw reads it (no flip)
reader.Update()
img = reader.GetOutput()
lo, hi = img.GetScalarRange()
if img.GetScalarTypeAsString() == "unsigned char":
    lo, hi = 0.0, 255.0
ext = [(d - 1) * s for d, s in zip(img.GetDimensions(), img.GetSpacing())]
diag = math.sqrt(sum(e * e for e in ext))

# vrw's "ramp" preset in native units: opacity 0 up to 0.15, rising to 0.6 at 1.
def native(t):
    return lo + t * (hi - lo)
otf = vtk.vtkPiecewiseFunction()
otf.AddPoint(native(0.0), 0.0)
otf.AddPoint(native(0.15), 0.0)
otf.AddPoint(native(1.0), 0.6)
ctf = vtk.vtkColorTransferFunction()
ctf.AddRGBPoint(native(0.0), 0.3, 0.3, 0.4)
ctf.AddRGBPoint(native(1.0), 1.0, 0.9, 0.8)

prop = vtk.vtkVolumeProperty()
prop.SetScalarOpacity(otf)
prop.SetColor(ctf)
prop.SetInterpolationTypeToLinear()
prop.SetScalarOpacityUnitDistance(min(img.GetSpacing()))  # opacity per voxel, as vrw
prop.SetShade(bool(a.shade))
prop.SetAmbient(0.25)
prop.SetDiffuse(0.7)
prop.SetSpecular(0.3)
prop.SetSpecularPower(24)

mapper = vtk.vtkFixedPointVolumeRayCastMapper()
mapper.SetInputConnection(reader.GetOutputPort())
mapper.SetAutoAdjustSampleDistances(0)
mapper.SetLockSampleDistanceToInputSpacing(0)
mapper.SetSampleDistance(a.step * min(img.GetSpacing()))
mapper.SetImageSampleDistance(1.0)
mapper.SetNumberOfThreads(a.threads)

volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
ren = vtk.vtkRenderer()
ren.AddVolume(volume)
ren.SetBackground(0, 0, 0)
win = vtk.vtkRenderWindow()
win.SetOffScreenRendering(1)
win.AddRenderer(ren)
win.SetSize(a.size, a.size)

# vrw's camera at azimuth = elevation = 0 is VTK's default: looking along -z with +y up,
# orthographic, the volume diagonal across the image.
cam = ren.GetActiveCamera()
c = [e / 2 for e in ext]
cam.SetFocalPoint(*c)
cam.SetPosition(c[0], c[1], c[2] + 2 * diag)
cam.SetViewUp(0, 1, 0)
cam.ParallelProjectionOn()
cam.SetParallelScale(diag / 2)
cam.SetClippingRange(0.5 * diag, 4 * diag)

win.Render()  # warm-up: builds the gradient/encoded-normal tables
times = []
for i in range(a.repeat):
    t0 = time.perf_counter()
    win.Render()
    times.append(time.perf_counter() - t0)
if a.out:
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.Update()
    wr = vtk.vtkPNGWriter()
    wr.SetFileName(a.out)
    wr.SetInputConnection(w2i.GetOutputPort())
    wr.Write()
print(json.dumps({"mapper": "vtkFixedPointVolumeRayCastMapper", "seconds": statistics.median(times),
                  "all": times, "shade": a.shade, "size": a.size, "step": a.step}))
