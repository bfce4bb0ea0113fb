"""Read a brittle ParaView series with VTK's own XML reader (an independent
implementation of the format) and print what it holds as JSON:
for each data set of series.pvd, its time, part name, counts and cell arrays."""
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import vtk
from vtk.util.numpy_support import vtk_to_numpy

pvd = Path(sys.argv[1])
out = []
for ds in ET.parse(pvd).getroot().iter("DataSet"):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(pvd.parent / ds.get("file")))
    reader.Update()
    if reader.GetErrorCode() != 0:
        sys.exit(f"VTK could not read {ds.get('file')}")
    poly = reader.GetOutput()
    cd = poly.GetCellData()
    arrays = {}
    for k in range(cd.GetNumberOfArrays()):
        a = cd.GetArray(k)
        arrays[a.GetName()] = vtk_to_numpy(a).tolist()
    out.append({
        "time": float(ds.get("timestep")),
        "name": ds.get("name"),
        "points": poly.GetNumberOfPoints(),
        "polys": poly.GetNumberOfPolys(),
        "lines": poly.GetNumberOfLines(),
        "arrays": arrays,
        "first_poly_points": [list(poly.GetPoint(poly.GetCell(0).GetPointId(i))) for i in range(poly.GetCell(0).GetNumberOfPoints())] if poly.GetNumberOfCells() > 0 else [],
    })
json.dump(out, sys.stdout)
