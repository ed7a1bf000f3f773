#!/usr/bin/python3
"""Check a legacy VTK file with the VTK library's own reader (the one ParaView uses).

    vtk_check.py FILE.vtk [--points N] [--cells M] [--arrays a,b,...]
                          [--point-arrays a,...] [--cell-arrays a,...]
                          [--cell-types 1,3] [--value NAME:INDEX:VALUE ...]
                          [--type NAME:float|double|int ...] [--points-type float|double]
    vtk_check.py FILE.vtk.series [--files K]

--arrays: names that must exist as point or cell data; --point-arrays /
--cell-arrays: where exactly.  --value checks component 0 of tuple INDEX of
array NAME equals VALUE (relative 1e-15: the files use %.17g); --type checks
the array's data type as VTK read it, --points-type that of the points.  A .series file
is parsed as JSON; every listed file must exist next to it, read with VTK, and
times must increase.  Prints "vtk_check: OK ..." and exits 0, or one line
"vtk_check: FAIL <file>: <what>" and exits 1.

Run with /usr/bin/python3 (the Debian python that has python3-vtk9).
"""
import argparse
import json
import os
import sys


def fail(path, what):
    print(f"vtk_check: FAIL {path}: {what}")
    sys.exit(1)


def names(data):
    return [data.GetArrayName(i) for i in range(data.GetNumberOfArrays())]


def read_vtk(path):
    try:
        import vtk  # noqa: F401 (python3-vtk9)
        from vtk import vtkGenericDataObjectReader
    except ImportError as e:
        fail(path, f"cannot import vtk ({e}); run with /usr/bin/python3 and python3-vtk9 installed")
    if not os.path.isfile(path):
        fail(path, "no such file")
    reader = vtkGenericDataObjectReader()
    reader.SetFileName(path)
    if not (reader.IsFilePolyData() or reader.IsFileUnstructuredGrid() or reader.IsFileStructuredGrid()
            or reader.IsFileRectilinearGrid() or reader.IsFileStructuredPoints()):
        fail(path, "not a legacy VTK dataset the reader recognises")
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(path, f"reader error code {reader.GetErrorCode()}")
    out = reader.GetOutput()
    if out is None:
        fail(path, "reader produced no data")
    return out


def check_series(path, args):
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        fail(path, f"not readable JSON: {e}")
    if doc.get("file-series-version") != "1.0":
        fail(path, f"file-series-version is {doc.get('file-series-version')!r}, expected '1.0'")
    files = doc.get("files")
    if not isinstance(files, list):
        fail(path, "no 'files' list")
    if args.files is not None and len(files) != args.files:
        fail(path, f"{len(files)} files listed, expected {args.files}")
    last = None
    folder = os.path.dirname(path)
    for entry in files:
        if not isinstance(entry, dict) or "name" not in entry or "time" not in entry:
            fail(path, f"entry {entry!r} lacks name or time")
        t = entry["time"]
        if not isinstance(t, (int, float)):
            fail(path, f"time of {entry['name']} is not a number")
        if last is not None and not t > last:
            fail(path, f"time {t} of {entry['name']} does not increase (previous {last})")
        last = t
        read_vtk(os.path.join(folder, entry["name"]))
    print(f"vtk_check: OK {path}: {len(files)} files")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("file")
    p.add_argument("--points", type=int)
    p.add_argument("--cells", type=int)
    p.add_argument("--arrays", default="")
    p.add_argument("--point-arrays", default="")
    p.add_argument("--cell-arrays", default="")
    p.add_argument("--cell-types", default="")
    p.add_argument("--value", action="append", default=[])
    p.add_argument("--type", action="append", default=[])
    p.add_argument("--points-type")
    p.add_argument("--files", type=int)
    args = p.parse_args()
    path = args.file
    if path.endswith(".series"):
        check_series(path, args)
        return
    out = read_vtk(path)
    n_points, n_cells = out.GetNumberOfPoints(), out.GetNumberOfCells()
    if args.points is not None and n_points != args.points:
        fail(path, f"{n_points} points, expected {args.points}")
    if args.cells is not None and n_cells != args.cells:
        fail(path, f"{n_cells} cells, expected {args.cells}")
    pd, cd = out.GetPointData(), out.GetCellData()
    pnames, cnames = names(pd), names(cd)
    for name in filter(None, args.arrays.split(",")):
        if name not in pnames and name not in cnames:
            fail(path, f"no array '{name}' (point data: {pnames}, cell data: {cnames})")
    for name in filter(None, args.point_arrays.split(",")):
        a = pd.GetArray(name)
        if a is None:
            fail(path, f"no point array '{name}' (point data: {pnames})")
        if a.GetNumberOfTuples() != n_points:
            fail(path, f"point array '{name}' has {a.GetNumberOfTuples()} tuples, expected {n_points}")
    for name in filter(None, args.cell_arrays.split(",")):
        a = cd.GetArray(name)
        if a is None:
            fail(path, f"no cell array '{name}' (cell data: {cnames})")
        if a.GetNumberOfTuples() != n_cells:
            fail(path, f"cell array '{name}' has {a.GetNumberOfTuples()} tuples, expected {n_cells}")
    if args.cell_types:
        want = {int(x) for x in args.cell_types.split(",")}
        got = {out.GetCellType(i) for i in range(n_cells)}
        if got != want:
            fail(path, f"cell types {sorted(got)}, expected {sorted(want)}")
    for spec in args.value:
        try:
            name, index, value = spec.rsplit(":", 2)
            index, value = int(index), float(value)
        except ValueError:
            fail(path, f"bad --value '{spec}' (NAME:INDEX:VALUE)")
        a = pd.GetArray(name) or cd.GetArray(name)
        if a is None:
            fail(path, f"no array '{name}' for --value")
        got = a.GetComponent(index, 0)
        if abs(got - value) > 1e-15 * max(abs(value), 1e-300):
            fail(path, f"{name}[{index}] = {got!r}, expected {value!r}")
    for spec in args.type:
        name, _, want = spec.rpartition(":")
        a = pd.GetArray(name) or cd.GetArray(name)
        if a is None:
            fail(path, f"no array '{name}' for --type")
        if a.GetDataTypeAsString() != want:
            fail(path, f"{name} is {a.GetDataTypeAsString()}, expected {want}")
    if args.points_type and out.GetPoints().GetData().GetDataTypeAsString() != args.points_type:
        fail(path, f"points are {out.GetPoints().GetData().GetDataTypeAsString()}, expected {args.points_type}")
    print(f"vtk_check: OK {path}: {n_points} points, {n_cells} cells, "
          f"point data {pnames}, cell data {cnames}")


if __name__ == "__main__":
    main()
