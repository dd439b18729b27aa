# normals_oriented_100k: estimate_normals (16 neighbours) + orient_normals_consistent_tangent_plane(16) on the first 100k of the points, with Open3D 0.16 (Debian python3-open3d; OMP_NUM_THREADS=1 as set
# by the runner, so one thread like the tgVM row). argv[4]: the inputs' directory.
import os
import sys

import numpy as np
import open3d as o3d

import harness  # the timing protocol (harness.py)

DATA = sys.argv[4]

points = np.asarray(o3d.io.read_point_cloud(os.path.join(DATA, "points_1m.xyz")).points)[:100000].copy()


def kernel():
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(16))
    cloud.orient_normals_consistent_tangent_plane(16)
    return np.asarray(cloud.normals)[0, 2]


r = harness.run(kernel)
print(f"result={r!r}")
