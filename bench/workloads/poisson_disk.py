# poisson_disk: sample_points_poisson_disk of the same torus, asked for as many points as the tgLang kernel's radius gives (POISSON_POINTS), with Open3D 0.16 (Debian python3-open3d; OMP_NUM_THREADS=1 as set
# by the runner, so one thread like the tgVM row). argv[4]: the inputs' directory.
import os
import sys

import numpy as np
import open3d as o3d

import harness  # the timing protocol (harness.py)

DATA = sys.argv[4]

POISSON_POINTS = 32097  # what poissonDiskSample(m, 0.05) returns on torus_noisy.ply
mesh = o3d.io.read_triangle_mesh(os.path.join(DATA, "torus_noisy.ply"))
r = harness.run(lambda: len(mesh.sample_points_poisson_disk(POISSON_POINTS).points))
print(f"result={r}")
