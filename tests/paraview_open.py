# Opens hrad's leaves, hierarchy and links files in ParaView itself (pvbatch) and filters them:
# Threshold on `level` over the hierarchy, a Calculator on `radiosity` over the leaves.
# Usage: pvbatch tests/paraview_open.py DIR   (DIR written by hrad solve --links)
import os
import sys

from paraview.simple import (Calculator, Threshold, XMLMultiBlockDataReader,
                             XMLUnstructuredGridReader)

directory = sys.argv[1]
leaves = XMLUnstructuredGridReader(FileName=[os.path.join(directory, "leaves.vtu")])
hierarchy = XMLMultiBlockDataReader(FileName=[os.path.join(directory, "hierarchy.vtm")])
links = XMLUnstructuredGridReader(FileName=[os.path.join(directory, "links.vtu")])
for source in (leaves, hierarchy, links):
    source.UpdatePipeline()

cells = {name: source.GetDataInformation().GetNumberOfCells()
         for name, source in (("leaves", leaves), ("hierarchy", hierarchy), ("links", links))}

deep = Threshold(Input=hierarchy)
deep.Scalars = ["CELLS", "level"]
deep.LowerThreshold = 1
deep.UpperThreshold = 1000
deep.UpdatePipeline()
cells["level >= 1"] = deep.GetDataInformation().GetNumberOfCells()

brightness = Calculator(Input=leaves)
brightness.AttributeType = "Cell Data"
brightness.ResultArrayName = "brightness"
brightness.Function = "mag(radiosity)"
brightness.UpdatePipeline()
low, high = brightness.CellData["brightness"].GetRange()

print(cells, "brightness", low, high)
assert all(n > 0 for n in cells.values()), cells
assert cells["level >= 1"] < cells["hierarchy"], cells
assert high > low >= 0
print("hrad-paraview-ok")
