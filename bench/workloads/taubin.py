# taubin: filter_smooth_taubin(10, 0.5, -0.53) of the same torus (uniform weights; returns a smoothed copy), with Open3D 0.16 (Debian python3-open3d; OMP_NUM_THREADS=1 as set
# by the runner, so one thread like the tgVM row). argv[4]: the inputs' directory.
import os
import sys

import numpy as np
import open3d as o3d

import harness  # the timing protocol (harness.py)

DATA = sys.argv[4]

mesh = o3d.io.read_triangle_mesh(os.path.join(DATA, "torus_noisy.ply"))
r = harness.run(lambda: mesh.filter_smooth_taubin(number_of_iterations=10, lambda_filter=0.5, mu=-0.53).vertices[0][0])
print(f"result={r!r}")
