# voxel_1m: voxel_down_sample(0.01) of the same 1M points, with Open3D 0.16 (Debian python3-open3d; OMP_NUM_THREADS=1 as set
# by the runner, so one thread like the tgVM row). argv[4]: the inputs' directory.
import os
import sys

import numpy as np
import open3d as o3d

import harness  # the timing protocol (harness.py)

DATA = sys.argv[4]

cloud = o3d.io.read_point_cloud(os.path.join(DATA, "points_1m.xyz"))
r = harness.run(lambda: len(cloud.voxel_down_sample(0.01).points))
print(f"result={r}")
