"""The real Schur form A = U T U^T side by side: `flexspace schur` (faer's blocked Hessenberg
reduction and multishift QR with aggressive early deflation) beside SciPy's `schur` (LAPACK
DGEES) on identical seeded Gaussian matrices written as Matrix Market files. Prints medians
(ms) of the decomposition alone (flexspace's own timing, which includes its two checking
products; the peer timed in Python around the call), ratios, and for each answer the backward
error ||A - U T U^T||_F / ||A||_F and ||U^T U - I||_F computed here in NumPy. Peers are
yardsticks, never runtime dependencies."""
import argparse, json, os, subprocess
import numpy as np
import scipy.io, scipy.linalg
from timing import median_time


def checks(a, u, t):
    n = a.shape[0]
    return (np.linalg.norm(a - u @ t @ u.T) / np.linalg.norm(a),
            np.linalg.norm(u.T @ u - np.eye(n)))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[100, 200, 400, 800])
    p.add_argument("--min-time", type=float, default=0.3)
    p.add_argument("--threads", type=int, default=1, help="flexspace --threads (the peer's BLAS threads: OPENBLAS_NUM_THREADS of the environment)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for n in args.sizes:
        rng = np.random.default_rng(5000 + n)
        a = rng.standard_normal((n, n))
        fa = f"{args.out}/a{n}.mtx"
        scipy.io.mmwrite(fa, a)
        fu, ft = f"{args.out}/u{n}.mtx", f"{args.out}/t{n}.mtx"
        ts = []
        for _ in range(5 if n <= 200 else 3):
            out = subprocess.run([args.flexspace, "--threads", str(args.threads), "schur", fa, "--out-u", fu, "--out-t", ft, "--json"],
                                 check=True, capture_output=True, text=True).stdout
            ts.append(json.loads(out)["timings_ms"]["solve"])
        dense = lambda m: m.toarray() if hasattr(m, "toarray") else np.asarray(m)
        u, t = dense(scipy.io.mmread(fu)), dense(scipy.io.mmread(ft))
        row = {"n": n, "flexspace_ms": float(np.median(ts))}
        row["flexspace_res"], row["flexspace_orth"] = checks(a, u, t)
        (ts_, zs), tp = median_time(lambda: scipy.linalg.schur(a), args.min_time)
        row["scipy_ms"] = tp
        row["scipy_res"], row["scipy_orth"] = checks(a, zs, ts_)
        rows.append(row)
        print(json.dumps(row), flush=True)
    print("\n   n  flexspace (ms)  SciPy/DGEES (ms)  flexspace/SciPy  backward errors flexspace / SciPy  ||U^T U - I|| flexspace / SciPy")
    for w in rows:
        print(f"{w['n']:4d}  {w['flexspace_ms']:14.2f}  {w['scipy_ms']:16.2f}  {w['flexspace_ms'] / w['scipy_ms']:15.2f}   "
              f"{w['flexspace_res']:.1e} / {w['scipy_res']:.1e}                   {w['flexspace_orth']:.1e} / {w['scipy_orth']:.1e}")


if __name__ == "__main__":
    main()
