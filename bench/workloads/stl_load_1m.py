# stl_load_1m: read_triangle_mesh of the same 1M-triangle binary STL, with Open3D 0.16 (Debian python3-open3d; OMP_NUM_THREADS=1 as set
# by the runner, so one thread like the tgVM row). argv[4]: the inputs' directory.
import os
import sys

import numpy as np
import open3d as o3d

import harness  # the timing protocol (harness.py)

DATA = sys.argv[4]

path = os.path.join(DATA, "torus_1m.stl")
r = harness.run(lambda: len(o3d.io.read_triangle_mesh(path).vertices))
print(f"result={r}")
