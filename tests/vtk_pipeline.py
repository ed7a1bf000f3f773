"""The VTK files ukiyane-post writes for a case are read back by the VTK
library's own legacy reader (the reader ParaView uses), with the expected
number of points, cells and arrays."""
import os
import re
import subprocess
import sys
import tempfile

import vtk

BIN = os.environ["UK_BIN_DIR"]
failures = []
passed = 0


def check(cond, what):
    global passed
    if cond:
        passed += 1
    else:
        failures.append(what)
        print("FAIL:", what)


def read(path):
    reader = vtk.vtkGenericDataObjectReader()
    reader.SetFileName(path)
    # ParaView's legacy reader reads every array, not only the first of each kind
    reader.ReadAllScalarsOn()
    reader.ReadAllVectorsOn()
    reader.ReadAllFieldsOn()
    reader.Update()
    return reader.GetOutput()


def arrays(data):
    pd, cd = data.GetPointData(), data.GetCellData()
    return ({pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())},
            {cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())})


with tempfile.TemporaryDirectory() as tmp:
    for scene in ["scenes/seed-floating-roof.yaml", "scenes/box-tank.yaml"]:
        name = os.path.splitext(os.path.basename(scene))[0]
        h5 = os.path.join(tmp, name, "mesh.h5")
        out = subprocess.run([os.path.join(BIN, "ukiyane-mesh"), scene, "-o", h5],
                             capture_output=True, text=True)
        check(out.returncode == 0, f"{scene}: ukiyane-mesh failed: {out.stderr.strip()}")
        m = re.search(r"mesh\s+(\d+) nodes, (\d+) triangles", out.stdout)
        check(m is not None, f"{scene}: no mesh report")
        nodes, tris = int(m.group(1)), int(m.group(2))
        r = re.search(r"(\d+) particles", out.stdout)
        vtkdir = os.path.join(tmp, name, "vtk")
        post = subprocess.run([os.path.join(BIN, "ukiyane-post"), h5, "--vtk", vtkdir, "-q"],
                              capture_output=True, text=True)
        check(post.returncode == 0, f"{scene}: ukiyane-post failed: {post.stderr.strip()}")

        mesh = read(os.path.join(vtkdir, "mesh.vtk"))
        check(mesh is not None and mesh.GetNumberOfPoints() == nodes,
              f"{name}/mesh.vtk: {mesh.GetNumberOfPoints()} points, expected {nodes}")
        check(mesh.GetNumberOfCells() == tris, f"{name}/mesh.vtk: {mesh.GetNumberOfCells()} cells, expected {tris}")
        _, cell_arrays = arrays(mesh)
        check("tag" in cell_arrays, f"{name}/mesh.vtk: no 'tag' cell array ({cell_arrays})")
        tag = mesh.GetCellData().GetArray("tag")
        check(tag is not None and tag.GetNumberOfTuples() == tris, f"{name}/mesh.vtk: tag array size")
        lo, hi = tag.GetRange()
        check(lo >= 0 and hi <= 3, f"{name}/mesh.vtk: tag values {lo}..{hi} outside 0..3")

        roof_path = os.path.join(vtkdir, "roof.vtk")
        if r:
            particles = int(r.group(1))
            roof = read(roof_path)
            check(roof.GetNumberOfPoints() == particles,
                  f"{name}/roof.vtk: {roof.GetNumberOfPoints()} points, expected {particles}")
            check(roof.GetNumberOfCells() == particles,
                  f"{name}/roof.vtk: {roof.GetNumberOfCells()} cells, expected {particles}")
            point_arrays, _ = arrays(roof)
            check({"radius", "layer", "part"} <= point_arrays, f"{name}/roof.vtk: arrays {point_arrays}")
        else:
            check(not os.path.exists(roof_path), f"{name}: roof.vtk written for a scene without a roof")

print(f"{passed} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
