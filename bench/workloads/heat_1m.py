# heat_1m: the reference for fdmGrid's heat method on 1000 x 1000 nodes: the same steps
# (Crane et al. 2013 as core/geom/heat_distance.cpp does them: a hat source of width h on
# the square's boundary, one backward Euler step with t = 4 h^2, the unit field turned
# round inside, the Neumann Poisson problem with node 0 pinned, the band shift) with SciPy
# (Debian python3-scipy): scipy.sparse matrices, scipy.sparse.linalg.splu factorisations
# made in the first (warm-up) call and reused, NumPy for the rest. Checksum: nodes with
# distance <= 0.
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import harness

n = 1000
h = 1.0 / (n - 1)
N = n * n
x = np.arange(n) * h
X, Y = np.meshgrid(x, x, indexing="ij")
lo, hi = 0.25, 0.75
inside = (X >= lo) & (X <= hi) & (Y >= lo) & (Y <= hi)
# exact distance to the square's boundary
dx = np.maximum(lo - X, X - hi)
dy = np.maximum(lo - Y, Y - hi)
outside_d = np.hypot(np.maximum(dx, 0), np.maximum(dy, 0))
inside_d = -np.maximum(dx, dy)
exact = np.where(inside, inside_d, outside_d)
band = exact <= 1.5 * h
u0 = np.where(exact < h, 1.0 - exact / h, 0.0).ravel()

# the grid graph's (degree - adjacency), x-major node order as in tgLang
one = np.ones(n)
path = sp.diags([-one[:-1], 2 * one, -one[:-1]], [-1, 0, 1], format="csr").tolil()
path[0, 0] = 1
path[n - 1, n - 1] = 1
path = path.tocsr()
eye = sp.identity(n, format="csr")
M = (sp.kron(path, eye) + sp.kron(eye, path)).tocsc()
factors = {}


def kernel():
    if not factors:
        factors["diffusion"] = spla.splu((M + 0.25 * sp.identity(N, format="csc")).tocsc())
        factors["poisson"] = spla.splu(M[1:, 1:].tocsc())
    u = factors["diffusion"].solve(u0).reshape(n, n)
    gx, gy = np.gradient(u, h, edge_order=1)
    length = np.hypot(gx, gy)
    outward = np.where(inside, 1.0, -1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        Xx = np.where(length > 0, outward * gx / length, 0.0)
        Xy = np.where(length > 0, outward * gy / length, 0.0)
    rhs = np.zeros((n, n))
    fx = 0.5 * (Xx[:-1, :] + Xx[1:, :]) * h  # edges along x
    rhs[:-1, :] -= fx
    rhs[1:, :] += fx
    fy = 0.5 * (Xy[:, :-1] + Xy[:, 1:]) * h
    rhs[:, :-1] -= fy
    rhs[:, 1:] += fy
    phi = np.zeros(N)
    phi[1:] = factors["poisson"].solve(rhs.ravel()[1:])
    phi = phi.reshape(n, n)
    phi += np.mean(exact[band] - phi[band])
    return int(np.count_nonzero(np.where(inside, np.minimum(phi, 0.0), np.maximum(phi, 0.0)) <= 0))


r = harness.run(kernel)
print(f"result={r}")
