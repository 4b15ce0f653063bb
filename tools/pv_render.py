# Draws a frame of a rockcut results.xdmf with ParaView (pvbatch): the discs as circles of
# their radius, the cracks as lines coloured by type (red tensile, blue shear) and the walls
# (the pick in green, the other walls in black), as the crack maps do (docs/user/rendering.md).
#   xvfb-run -a pvbatch tools/pv_render.py out/cut/results.xdmf picture.png [--frame K]
#                      [--size 1600x1000] [--centre X_MM,Y_MM --width-mm W]
import argparse
import os
import xml.etree.ElementTree as ET

from paraview.simple import (ColorBy, ExtractBlock, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar,
                             Render, SaveScreenshot, Show, XDMFReader)
from paraview.vtk.vtkCommonCore import vtkIndent

ap = argparse.ArgumentParser()
ap.add_argument("xdmf")
ap.add_argument("png")
ap.add_argument("--frame", type=int, default=-1, help="frame from 0; -1 the last")
ap.add_argument("--size", default="1600x1000")
ap.add_argument("--centre", default="", help="x_mm,y_mm of the picture's centre")
ap.add_argument("--width-mm", type=float, default=0, help="width shown [mm]; 0 for all")
a = ap.parse_args()

reader = XDMFReader(FileNames=[os.path.abspath(a.xdmf)])
reader.UpdatePipelineInformation()
tv = reader.TimestepValues
times = [float(v) for v in tv] if hasattr(tv, "__len__") else [float(tv)]
t = times[a.frame]
w, h = (int(v) for v in a.size.split("x"))
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [w, h]
view.ViewTime = t
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
try:  # ParaView 5.10+: the background is the palette's unless told otherwise
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass


# The reader labels the blocks "rock[1]", "cracks[1]", "walls[1]": find their selectors.
reader.UpdatePipeline(t)
hierarchy = reader.GetDataInformation().DataInformation.GetHierarchy()
nodes = ET.fromstring(hierarchy.SerializeToXML(vtkIndent()))


def block(name):
    for n in nodes:
        if n.get("label", "").split("[")[0] == name:
            return ExtractBlock(Input=reader, Selectors=["/Root/" + n.tag])
    return None


discs = Show(block("rock"), view)
discs.SetRepresentationType("Point Gaussian")
discs.ShaderPreset = "Plain circle"
discs.ScaleByArray = 1
discs.SetScaleArray = ["POINTS", "radius"]
discs.GaussianRadius = 1.0
try:  # the radius as it is, not mapped through a transfer function
    discs.UseScaleFunction = 0
except AttributeError:
    pass
discs.ColorArrayName = ["POINTS", ""]
discs.AmbientColor = discs.DiffuseColor = [0.72, 0.72, 0.72]

crack_block = block("cracks")  # absent before the first crack
if crack_block is not None:
    cracks = Show(crack_block, view)
    ColorBy(cracks, ("CELLS", "crack_type"))
    lut = GetColorTransferFunction("crack_type")
    lut.InterpretValuesAsCategories = 1
    lut.Annotations = ["0", "tensile", "1", "shear"]
    lut.IndexedColors = [0.85, 0.0, 0.0, 0.0, 0.2, 0.9]
    cracks.LineWidth = 3.0
    cracks.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "crack"
    bar.TitleColor = bar.LabelColor = [0, 0, 0]

wall_block = block("walls")
walls = Show(wall_block, view) if wall_block is not None else None
if walls is not None:
    ColorBy(walls, ("CELLS", "wall_group"))
    wl = GetColorTransferFunction("wall_group")
    wl.InterpretValuesAsCategories = 1
    # The group names are in results.h5 (walls' group_names attribute): the pick in green.
    names = []
    try:
        import h5py
        with h5py.File(os.path.splitext(os.path.abspath(a.xdmf))[0] + ".h5", "r") as f:
            names = [n.decode() if isinstance(n, bytes) else str(n)
                     for n in f["walls"].attrs["group_names"]]
    except Exception:
        pass
    ann, colours = [], []
    for g, n in enumerate(names or ["walls"]):
        ann += [str(g), n]
        colours += [0.0, 0.6, 0.1] if n == "pick" else [0.0, 0.0, 0.0]
    wl.Annotations = ann
    wl.IndexedColors = colours
    walls.LineWidth = 3.0


view.InteractionMode = "2D"
view.CameraParallelProjection = 1
Render(view)  # the first render resets the camera: set it after
view.ResetCamera()
if a.centre and a.width_mm > 0:
    cx, cy = (float(v) * 1e-3 for v in a.centre.split(","))
    view.CameraFocalPoint = [cx, cy, 0]
    view.CameraPosition = [cx, cy, 1]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = 0.5 * a.width_mm * 1e-3 * h / w
Render(view)
SaveScreenshot(a.png, view, ImageResolution=[w, h])
print("pv_render: frame %d (t = %.6g s) of %s -> %s" % (a.frame % len(times), t, a.xdmf, a.png))
