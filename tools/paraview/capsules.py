# Draws a colony exported by `colony export RESULT.h5` (cells.pvd, the default
# vtk format, or cells.xmf with --format xdmf) as capsules in ParaView: each
# cell a tube from x - (l/2) u to x + (l/2) u of radius d0/2 with a sphere on
# each end, coloured by S = cos 2 alpha (against theta-hat on a sphere, x-hat
# on flat scenes) or any per-cell array.
#
#   xvfb-run -a pvbatch tools/paraview/capsules.py out/sphere/cells.pvd --out sphere.png [--frame -1] [--color S]
#
# The .pvd is opened with OpenDataFile, no reader named (ParaView picks its
# PVD reader); a .xmf with the XDMF Reader (OpenDataFile would pick Xdmf3,
# which reads none of its hyperslabs). In the ParaView GUI: open the file,
# then View > Python Shell > Run Script with this file (it draws into the
# active view and prints what it read). Prints "frames T, first N0 points,
# last N1 points".
import argparse, re, sys
from paraview.simple import *

ap = argparse.ArgumentParser()
ap.add_argument("file", help="cells.pvd (colony export) or cells.xmf (colony export --format xdmf)")
ap.add_argument("--out", default=None, help="PNG to write (default: only draw)")
ap.add_argument("--frame", type=int, default=-1, help="time step index (default the last)")
ap.add_argument("--color", default="S", help="S or a per-cell array: length, growth_rate, birth_time, id")
ap.add_argument("--size", type=int, default=800)
args = ap.parse_args([a for a in sys.argv[1:]])

if args.file.endswith(".xmf"):
    reader = XDMFReader(FileNames=[args.file])
    reader.PointArrayStatus = ["axis", "length", "growth_rate", "birth_time", "id", "parent"]
else:
    reader = OpenDataFile(args.file)
    if reader is None:
        sys.exit("capsules.py: ParaView has no reader for %s" % args.file)
times = list(reader.TimestepValues) or [0.0]
counts = []
for t in (times[0], times[-1]):
    reader.UpdatePipeline(t)
    counts.append(reader.GetDataInformation().GetNumberOfPoints())
print("frames %d, first %d points, last %d points" % (len(times), counts[0], counts[1]))

# the cell diameter and the sphere's radius: the .pvd's field data, the .xmf's Information
def info(name, default):
    if args.file.endswith(".xmf"):
        m = re.search(r'Name="%s" Value="([^"]+)"' % name, open(args.file).read())
        return float(m.group(1)) if m else default
    return reader.FieldData[name].GetRange()[0] if name in reader.FieldData.keys() else default
d0, radius = info("cell_diameter_um", 1.0), info("sphere_radius_um", 0.0)
print("cell diameter %g um, sphere radius %g um" % (d0, radius))

# cells -> segments: 2 points and one line per cell, the arrays copied to both ends, plus S
segments = ProgrammableFilter(Input=reader)
segments.OutputDataSetType = "vtkPolyData"
segments.Script = """
import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
inp = dsa.WrapDataObject(self.GetInputDataObject(0, 0))
x = np.asarray(inp.Points).reshape(-1, 3); u = np.asarray(inp.PointData['axis']).reshape(-1, 3)
l = np.asarray(inp.PointData['length']).reshape(-1)
n = len(l)
ends = np.empty((2 * n, 3)); ends[0::2] = x - 0.5 * l[:, None] * u; ends[1::2] = x + 0.5 * l[:, None] * u
if %(sphere)d:
    r = np.linalg.norm(x, axis=1); rho = np.hypot(x[:, 0], x[:, 1])
    ct = np.where(r > 0, x[:, 2] / np.maximum(r, 1e-300), 1.0); st = np.where(r > 0, rho / np.maximum(r, 1e-300), 0.0)
    cp = np.where(rho > 0, x[:, 0] / np.maximum(rho, 1e-300), 1.0); sp = np.where(rho > 0, x[:, 1] / np.maximum(rho, 1e-300), 0.0)
    e = np.stack([ct * cp, ct * sp, -st], axis=1)
else:
    e = np.tile([1.0, 0.0, 0.0], (n, 1))
S = 2.0 * np.sum(u * e, axis=1) ** 2 / np.maximum(np.sum(u * u, axis=1), 1e-300) - 1.0
out = self.GetPolyDataOutput()
pts = vtkPoints(); pts.SetData(numpy_to_vtk(ends, deep=1)); out.SetPoints(pts)
conn = np.empty((n, 3), dtype=np.int64); conn[:, 0] = 2; conn[:, 1] = np.arange(0, 2 * n, 2); conn[:, 2] = conn[:, 1] + 1
lines = vtkCellArray(); lines.SetCells(n, numpy_to_vtkIdTypeArray(conn.reshape(-1), deep=1)); out.SetLines(lines)
def add(name, v):
    a = numpy_to_vtk(np.repeat(np.asarray(v, dtype=float), 2), deep=1); a.SetName(name); out.GetPointData().AddArray(a)
add('S', S)
for name in ('length', 'growth_rate', 'birth_time', 'id'):
    if name in inp.PointData.keys(): add(name, np.asarray(inp.PointData[name]).reshape(-1))
""" % {"sphere": 1 if radius > 0 else 0}

tube = Tube(Input=segments)
tube.Radius = 0.5 * d0
tube.NumberofSides = 16
caps = Glyph(Input=segments, GlyphType="Sphere")
caps.ScaleArray = ["POINTS", "No scale array"]
caps.ScaleFactor = d0
caps.GlyphMode = "All Points"

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [args.size, args.size]
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.OrientationAxesVisibility = 0
view.ViewTime = times[args.frame]
lut = GetColorTransferFunction(args.color)
if args.color == "S":
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(-1.0, 1.0)
for src in (tube, caps):
    disp = Show(src, view)
    ColorBy(disp, ("POINTS", args.color))
    disp.LookupTable = lut
if args.color != "S":
    GetDisplayProperties(tube, view).RescaleTransferFunctionToDataRange(True, False)
if radius > 0:
    ball = Sphere(Radius=radius - 0.02 * d0, ThetaResolution=64, PhiResolution=64)
    Show(ball, view).DiffuseColor = [0.8, 0.8, 0.8]
bar = GetScalarBar(lut, view)
bar.Title = args.color
bar.ComponentTitle = ""
bar.TitleColor = [0, 0, 0]
bar.LabelColor = [0, 0, 0]
bar.Visibility = 1
view.CameraPosition = [4 * (radius if radius > 10.0 else 10.0), 0, 0] if radius > 0 else [0, 0, 100]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1] if radius > 0 else [0, 1, 0]
view.CameraParallelProjection = 1
ResetCamera(view)
Render(view)
if args.out:
    SaveScreenshot(args.out, view, ImageResolution=[args.size, args.size])
    print("wrote", args.out)
