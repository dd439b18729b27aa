# knn_1m: a kD-tree over the same 1M points, then 17 neighbours of each (itself and 16 others), with Open3D 0.16 (Debian python3-open3d; OMP_NUM_THREADS=1 as set
# by the runner, so one thread like the tgVM row). argv[4]: the inputs' directory.
import os
import sys

import numpy as np
import open3d as o3d

import harness  # the timing protocol (harness.py)

DATA = sys.argv[4]

points = o3d.core.Tensor(np.asarray(o3d.io.read_point_cloud(os.path.join(DATA, "points_1m.xyz")).points))


def kernel():
    nns = o3d.core.nns.NearestNeighborSearch(points)
    nns.knn_index()
    idx, _ = nns.knn_search(points, 17)
    return int(idx[0, 1].item()) + int(idx[999999, 16].item())


r = harness.run(kernel)
print(f"result={r}")
