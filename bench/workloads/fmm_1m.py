# fmm_1m: the reference for fdmGrid's fast marching on 1000 x 1000 nodes: SciPy's exact
# Euclidean distance transform (scipy.ndimage.distance_transform_edt, Debian
# python3-scipy), signed from the same inside mask (the square [0.25, 0.75]^2, boundary
# nodes inside). An EDT measures to the nearest node of the other side, not to the curve:
# the standard grid baseline, not the same answer. Checksum: nodes with distance <= 0.
import sys

import numpy as np
from scipy import ndimage

import harness

n = 1000
h = 1.0 / (n - 1)
x = np.arange(n) * h
X, Y = np.meshgrid(x, x, indexing="ij")
inside = (X >= 0.25) & (X <= 0.75) & (Y >= 0.25) & (Y <= 0.75)


def kernel():
    phi = (ndimage.distance_transform_edt(~inside) - ndimage.distance_transform_edt(inside)) * h
    return int(np.count_nonzero(phi <= 0))


r = harness.run(kernel)
print(f"result={r}")
