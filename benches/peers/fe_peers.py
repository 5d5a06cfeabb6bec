"""The lowest 34 modes of the free-free frame lattice mast side by side: `flexspace modes` (block
shift-invert Krylov on faer's sparse Cholesky, automatic shift, and at a given shift) beside
SciPy's eigsh in shift-invert mode (ARPACK + SuperLU) at the shift flexspace chose, on the same
K and M (Matrix Market files written by examples/fe_export.rs). Prints the solve times (flexspace's
own timing of the eigensolution, file reading excluded; eigsh timed in Python around the call),
the frequencies both find, and the largest relative residual of each answer by one definition
computed here: ||K phi - lam M phi|| / ((||K||_1 + |lam| ||M||_1) ||phi||). Peers are yardsticks,
never runtime dependencies.

    python benches/peers/fe_peers.py --flexspace FLEXSPACE --out DIR [--lattices 5x5x67 10x10x167]
"""
import argparse, json, os, subprocess, time
import numpy as np
import scipy.io, scipy.sparse.linalg as sla

COUNT = 34

def rel_residuals(k, m, lam, phi):
    nk = abs(k).sum(axis=0).max(); nm = abs(m).sum(axis=0).max()
    out = []
    for i in range(phi.shape[1]):
        v = phi[:, i]
        r = k @ v - lam[i] * (m @ v)
        out.append(np.linalg.norm(r) / ((nk + abs(lam[i]) * nm) * np.linalg.norm(v)))
    return max(out)

def flexspace(fx, kf, mf, shapes, shift=None, threads=1):
    cmd = [fx, "--threads", str(threads), "modes", kf, mf, "--count", str(COUNT), "--shapes", shapes, "--json"]
    if shift is not None:
        cmd += ["--shift", repr(shift)]
    v = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return v

def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--lattices", nargs="+", default=["5x5x67", "10x10x167"])
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    rows = []
    for lat in args.lattices:
        nx, ny, nz = lat.split("x")
        d = f"{args.out}/{lat}"
        os.makedirs(d, exist_ok=True)
        subprocess.run(["cargo", "run", "--quiet", "--release", "--example", "fe_export", "--", nx, ny, nz, d],
                       cwd=root, check=True, capture_output=True)
        kf, mf, sf = f"{d}/lattice_K.mtx", f"{d}/lattice_M.mtx", f"{d}/shapes.mtx"
        k = scipy.io.mmread(kf).tocsc(); m = scipy.io.mmread(mf).tocsc()
        n = k.shape[0]
        reps = 3 if n <= 50000 else 1
        row = {"dof": n}
        runs = [flexspace(args.flexspace, kf, mf, sf) for _ in range(reps)]
        v = min(runs, key=lambda r: r["timings_ms"][1])
        sigma = v["modes"]["shift"]
        phi = scipy.io.mmread(sf)
        lam = np.array(v["modes"]["eigenvalues"])
        row.update({"flexspace_auto_ms": v["timings_ms"][1], "shift": sigma, "dimension": v["modes"]["dimension"],
                    "flexspace_res": rel_residuals(k, m, lam, phi),
                    "flexspace_omega6": v["modes"]["frequencies"][6], "flexspace_omega33": v["modes"]["frequencies"][33]})
        runs = [flexspace(args.flexspace, kf, mf, sf, shift=sigma) for _ in range(reps)]
        row["flexspace_given_ms"] = min(r["timings_ms"][1] for r in runs)
        best, w, vv = float("inf"), None, None
        for _ in range(reps):
            t = time.perf_counter()
            w, vv = sla.eigsh(k, k=COUNT, M=m, sigma=sigma, which="LM")
            best = min(best, time.perf_counter() - t)
        o = np.argsort(w); w, vv = w[o], vv[:, o]
        row.update({"eigsh_ms": 1e3 * best, "eigsh_res": rel_residuals(k, m, w, vv),
                    "eigsh_omega6": float(np.sqrt(max(w[6], 0))), "eigsh_omega33": float(np.sqrt(max(w[33], 0)))})
        print(json.dumps(row), flush=True)
        rows.append(row)
    print()
    print(f"{'dof':>7}  {'flexspace auto (ms)':>19}  {'at its shift':>12}  {'eigsh (ms)':>10}  {'eigsh/auto':>10}  {'dim':>4}  "
          f"{'omega_6 flexspace / eigsh':>27}  {'omega_33 flexspace / eigsh':>28}  residuals flexspace / eigsh")
    for r in rows:
        print(f"{r['dof']:>7}  {r['flexspace_auto_ms']:>19.1f}  {r['flexspace_given_ms']:>12.1f}  {r['eigsh_ms']:>10.1f}  "
              f"{r['eigsh_ms'] / r['flexspace_auto_ms']:>9.2f}x  {r['dimension']:>4}  "
              f"{r['flexspace_omega6']:>13.10f} / {r['eigsh_omega6']:<13.10f} {r['flexspace_omega33']:>13.10f} / {r['eigsh_omega33']:<14.10f}  "
              f"{r['flexspace_res']:.1e} / {r['eigsh_res']:.1e}")

if __name__ == "__main__":
    main()
