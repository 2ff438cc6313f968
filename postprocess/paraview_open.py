"""Opens a cello run in ParaView: the cells coloured by type, with a
legend of the type names, over the chemoattractant field coloured by c.

In ParaView: View → Python Shell → Run Script, after setting the run's
directory in CELLO_RUN (or edit RUN below); from a shell:

    pvpython postprocess/paraview_open.py output/aggregation-diffusion \
        [--time 750] [--screenshot top.png]

The cells come from cells.pvd (.vtp frames) or, if there is none, from
cells.xdmf (Output/Format = hdf5). --check only opens the files and prints
what it found (the arrays, the frames, the type names): no rendering.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtk_surface import read_pvd, type_names  # noqa: E402

import paraview.simple as pv  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("run", nargs="?", default=os.environ.get("CELLO_RUN", "."))
parser.add_argument("--time", type=float)
parser.add_argument("--screenshot")
parser.add_argument("--check", action="store_true")
args = parser.parse_args()

pvd = os.path.join(args.run, "cells.pvd")
xdmf = os.path.join(args.run, "cells.xdmf")
if os.path.exists(pvd):
    cells = pv.PVDReader(FileName=pvd)
    names = type_names(read_pvd(pvd)[0][1])
elif os.path.exists(xdmf):
    cells = pv.XDMFReader(FileNames=[xdmf])
    names = {}
else:
    sys.exit(f"paraview_open: {args.run} has neither cells.pvd nor cells.xdmf")
cells.UpdatePipelineInformation()
times = list(cells.TimestepValues) if cells.TimestepValues else [0.0]
field_file = os.path.join(args.run, "field.pvd")
field = pv.PVDReader(FileName=field_file) if os.path.exists(field_file) else None

if args.check:
    cells.UpdatePipeline(times[-1])
    data = pv.servermanager.Fetch(cells)
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    arrays = [data.GetCellData().GetArrayName(i) for i in range(data.GetCellData().GetNumberOfArrays())]
    print(f"cells: {len(times)} frames, {data.GetNumberOfPoints()} points, "
          f"{data.GetNumberOfCells()} facets, facet arrays {arrays}, types {names}")
    if field is not None:
        field.UpdatePipeline(times[-1])
        print(f"field: point arrays {list(field.PointData.keys())}")
    sys.exit(0)

view = pv.GetActiveViewOrCreate("RenderView")
shown = None
if field is not None:
    # The field on the substrate, the cells standing on it.
    shown = pv.Show(field, view)
    pv.ColorBy(shown, ("POINTS", "c"))
    shown.SetScalarBarVisibility(view, True)
display = pv.Show(cells, view)
pv.ColorBy(display, ("CELLS", "type"))
lut = pv.GetColorTransferFunction("type")
lut.InterpretValuesAsCategories = 1
annotations = []
for index in sorted(names):
    annotations += [str(index), names[index]]
if annotations:
    lut.Annotations = annotations
palette = [0.89, 0.10, 0.11, 0.22, 0.49, 0.72, 0.30, 0.69, 0.29, 0.60, 0.31, 0.64]
lut.IndexedColors = palette[: 3 * max(1, len(names))]
display.SetScalarBarVisibility(view, True)
scene = pv.GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = args.time if args.time is not None else times[-1]
if shown is not None:
    # The field's colours span its values at the time shown, not at t = 0.
    shown.RescaleTransferFunctionToDataRange(False, True)
# From above, framing the cells (the field's domain is far larger).
cells.UpdatePipeline(scene.AnimationTime)
x0, x1, y0, y1, z0, z1 = cells.GetDataInformation().GetBounds()
extent = max(x1 - x0, y1 - y0, 1e-6)
view.CameraViewAngle = 30
view.CameraFocalPoint = [0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1)]
# A 30° view holds 0.54 × the distance: the cells and a margin around.
view.CameraPosition = [0.5 * (x0 + x1), 0.5 * (y0 + y1), z1 + 2.6 * extent]
view.CameraViewUp = [0, 1, 0]
pv._DisableFirstRenderCameraReset()  # keep this camera on the first render
pv.Render(view)
if args.screenshot:
    pv.SaveScreenshot(args.screenshot, view, ImageResolution=[1200, 900])
    print(f"wrote {args.screenshot}")
