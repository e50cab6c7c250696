# The oracle comparison drawn inside ParaView from hrad's bundle: one view per oracle, laid out
# like the paper's Fig. 1 (two columns, in the bundle's order: TP|TI, KS|IS, RS|MI), coloured by
# luminance with one colour range for all panels, saved as one PNG.
# Usage: pvbatch vis/paraview/compare_oracles.py DIR/compare.vtm [OUT.png]
import os
import sys
import tempfile
import xml.etree.ElementTree as ElementTree

from paraview.simple import (ColorBy, CreateView, Delete, ExtractBlock, GetColorTransferFunction,
                             Render, SaveScreenshot, Show, Text, XMLMultiBlockDataReader)
from vtkmodules.vtkFiltersCore import vtkImageAppend
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter

bundle = sys.argv[1]
output = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(bundle), "compare_paraview.png")
names = [d.get("name") for d in ElementTree.parse(bundle).getroot().iter("DataSet")]
reader = XMLMultiBlockDataReader(FileName=[bundle])
reader.UpdatePipeline()

panel, columns = 400, 2
blocks = []
for name in names:
    block = ExtractBlock(Input=reader)
    block.Selectors = ["/Root/" + name]
    block.UpdatePipeline()
    blocks.append(block)
# One colour range for all panels, set by the brightest non-emitting surfaces (not the light).
high = max(b.CellData["luminance"].GetRange()[1] for b in blocks) / 20
luminance = GetColorTransferFunction("luminance")
luminance.AutomaticRescaleRangeMode = "Never"

scratch = tempfile.mkdtemp()
files = []
for name, block in zip(names, blocks):
    view = CreateView("RenderView")
    view.ViewSize = [panel, panel]
    view.OrientationAxesVisibility = 0
    view.Background = [0, 0, 0]
    view.UseColorPaletteForBackground = 0
    shown = Show(block, view)
    ColorBy(shown, ("CELLS", "luminance"))
    luminance.RescaleTransferFunction(0.0, high)
    shown.SetScalarBarVisibility(view, False)
    shown.Ambient, shown.Diffuse = 1.0, 0.0  # radiosity is the light: no shading on top
    Show(Text(Text=name.upper()), view)
    Render(view)  # the first render resets the camera: set ours after it
    camera = view.GetActiveCamera()
    camera.SetPosition(278, 273, -800)
    camera.SetFocalPoint(278, 273, 0)
    camera.SetViewUp(0, 1, 0)
    camera.SetViewAngle(39.3)
    Render(view)
    files.append(os.path.join(scratch, name + ".png"))
    SaveScreenshot(files[-1], view, ImageResolution=[panel, panel])
    Delete(view)

# Tile: rows top to bottom (images grow upwards, so the first row is appended last).
rows = vtkImageAppend()
rows.SetAppendAxis(1)
keep = []
for start in reversed(range(0, len(files), columns)):
    row = vtkImageAppend()
    row.SetAppendAxis(0)
    for path in files[start:start + columns]:
        png = vtkPNGReader()
        png.SetFileName(path)
        png.Update()
        keep.append(png)
        row.AddInputData(png.GetOutput())
    row.Update()
    keep.append(row)
    rows.AddInputData(row.GetOutput())
rows.Update()
writer = vtkPNGWriter()
writer.SetFileName(output)
writer.SetInputData(rows.GetOutput())
writer.Write()
print("wrote", output)
