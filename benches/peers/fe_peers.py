"""SciPy peer for the lowest 34 modes of the frame lattice (K, M from examples/fe_export.rs):
scipy.sparse.linalg.eigsh in shift-invert mode (ARPACK + SuperLU), best of 3 runs.

    python benches/peers/fe_peers.py DIR SIGMA
"""
import sys, time
import numpy as np
import scipy.io, scipy.sparse.linalg as sla

d, sigma = sys.argv[1], float(sys.argv[2])
K = scipy.io.mmread(f"{d}/lattice_K.mtx").tocsc()
M = scipy.io.mmread(f"{d}/lattice_M.mtx").tocsc()
best = float("inf")
for _ in range(3):
    t = time.perf_counter()
    w, v = sla.eigsh(K, k=34, M=M, sigma=sigma, which="LM")
    best = min(best, time.perf_counter() - t)
w = np.sort(w)
r = max(np.linalg.norm(K @ v[:, i] - w[i] * (M @ v[:, i])) for i in range(34))
print(f"n {K.shape[0]}: eigsh 34 modes {best*1e3:.1f} ms; omega[6] {np.sqrt(max(w[6],0)):.10f}, omega[33] {np.sqrt(max(w[33],0)):.10f}; max abs residual {r:.2e}")
