"""Read a brittle ParaView series with VTK's own XML reader (an independent
implementation of the format) and print what it holds as JSON:
for each data set of series.pvd, its time, part name, counts and cell arrays;
then crack_paths.vtp beside it (name "crack_paths", time null), with the
length of each of its polylines summed from the points VTK read."""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import vtk
from vtk.util.numpy_support import vtk_to_numpy

pvd = Path(sys.argv[1])
out = []


def read(path, name, time):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    if reader.GetErrorCode() != 0:
        sys.exit(f"VTK could not read {path}")
    poly = reader.GetOutput()
    cd = poly.GetCellData()
    arrays = {}
    for k in range(cd.GetNumberOfArrays()):
        a = cd.GetArray(k)
        arrays[a.GetName()] = vtk_to_numpy(a).tolist()
    # GetCell returns one cell object that the next call overwrites: read
    # each cell's points at once.
    points = []
    for c in range(poly.GetNumberOfCells()):
        cell = poly.GetCell(c)
        points.append([poly.GetPoint(cell.GetPointId(i)) for i in range(cell.GetNumberOfPoints())])
    out.append({
        "time": time,
        "name": name,
        "points": poly.GetNumberOfPoints(),
        "polys": poly.GetNumberOfPolys(),
        "lines": poly.GetNumberOfLines(),
        "arrays": arrays,
        "first_poly_points": [list(p) for p in points[0]] if points else [],
        "line_lengths": [
            sum(((q[0] - p[0]) ** 2 + (q[1] - p[1]) ** 2) ** 0.5 for p, q in zip(pts, pts[1:]))
            for pts in points
        ] if poly.GetNumberOfLines() > 0 else [],
    })


for ds in ET.parse(pvd).getroot().iter("DataSet"):
    read(pvd.parent / ds.get("file"), ds.get("name"), float(ds.get("timestep")))
read(pvd.parent / "crack_paths.vtp", "crack_paths", None)
json.dump(out, sys.stdout)
