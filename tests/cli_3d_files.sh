#!/bin/bash
# The 3D files (centerlines .vtk/.vtu with their .pvd and .vtk.series, surfaces .stl/.obj)
# read the way users read them, by meshio: one unit (mm), the tube's radius and natural
# curvature at each node (tests/test_3d_files.py). Exit 77 when meshio is missing.
cli=$1
exec /usr/bin/python3 "$(dirname "$0")/test_3d_files.py" "$cli"
