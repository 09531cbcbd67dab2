"""Reads .vtu files with VTK's own reader (python3-vtk9) and prints what they hold as JSON, for the tests
in tests/cli/vtu_cli_test.cpp: per file its cell count, cell types, every cell's points, the cell data
and the field data. Floats go out by repr (shortest round-trip digits), NaN as null. One process for
several files: importing vtk takes most of a run.

    /usr/bin/python3 tests/cli/read_vtu.py FILE.vtu...     # {"FILE.vtu": {...}, ...}
"""
import json
import math
import sys

import vtk


def plain(value):
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def values(array):
    if isinstance(array, vtk.vtkStringArray):
        return [array.GetValue(k) for k in range(array.GetNumberOfValues())]
    n, c = array.GetNumberOfTuples(), array.GetNumberOfComponents()
    return [plain(array.GetComponent(t, k)) for t in range(n) for k in range(c)]


def read(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        sys.exit("vtkXMLUnstructuredGridReader failed on " + path)
    grid = reader.GetOutput()
    cells = []
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        cells.append([list(grid.GetPoint(ids.GetId(k))) for k in range(ids.GetNumberOfIds())])
    cell_data = grid.GetCellData()
    field_data = grid.GetFieldData()
    out = {
        "cells": grid.GetNumberOfCells(),
        "types": [grid.GetCellType(c) for c in range(grid.GetNumberOfCells())],
        "points": cells,
        "cell_data": {cell_data.GetArrayName(k): values(cell_data.GetAbstractArray(k))
                      for k in range(cell_data.GetNumberOfArrays())},
        "field_data": {field_data.GetArrayName(k): values(field_data.GetAbstractArray(k))
                       for k in range(field_data.GetNumberOfArrays())},
    }
    return out


if __name__ == "__main__":
    print(json.dumps({path: read(path) for path in sys.argv[1:]}))
