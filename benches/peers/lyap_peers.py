"""Continuous Lyapunov equation A^T X + X A + Q = 0 side by side: flexspace `lyapunov` (sign
function, checked, else Bartels-Stewart) beside SciPy's solve_continuous_lyapunov and SLICOT's
SB03MD (slycot, Bartels-Stewart), on identical seeded problems written as Matrix Market files.
Prints sizes, medians (ms) of the solve alone (flexspace's own timing of the kernel, file
reading excluded; the peers timed in Python around the call), ratios, and the relative
residual of each answer by one definition computed here in NumPy. Peers are yardsticks, never
runtime dependencies."""
import argparse, json, os, subprocess
import numpy as np
import scipy.io, scipy.linalg
from timing import median_time

def residual(a, q, x):
    res = a.T @ x + x @ a + q
    return np.linalg.norm(res) / (2 * np.linalg.norm(a) * np.linalg.norm(x) + np.linalg.norm(q))

def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[100, 200, 400, 800])
    p.add_argument("--min-time", type=float, default=0.3)
    p.add_argument("--threads", type=int, default=1, help="flexspace --threads (the peers' BLAS threads: OPENBLAS_NUM_THREADS of the environment)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    try:
        import slycot
    except ImportError:
        slycot = None
    rows = []
    for n in args.sizes:
        rng = np.random.default_rng(3000 + n)
        # stable, spectrum in the disc of radius ~1 about -1.5
        a = rng.standard_normal((n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
        l = rng.standard_normal((n, n)) / np.sqrt(n)
        q = l @ l.T + np.eye(n)
        fa, fq = f"{args.out}/a{n}.mtx", f"{args.out}/q{n}.mtx"
        scipy.io.mmwrite(fa, a); scipy.io.mmwrite(fq, q)
        row = {"n": n}
        for method in ["auto", "schur"]:
            ts, x, route = [], None, None
            for _ in range(5 if n <= 200 else 3):
                out = subprocess.run([args.flexspace, "lyapunov", "--a", fa, "--q", fq, "--method", method, "--json", "--threads", str(args.threads)],
                                     check=True, capture_output=True, text=True).stdout
                v = json.loads(out); ts.append(v["timings_ms"]["solve"]); x = np.array(v["x"]); route = v["route"]
            row[f"flexspace_{method}_ms"] = float(np.median(ts))
            row[f"flexspace_{method}_res"] = residual(a, q, x)
            row[f"flexspace_{method}_route"] = list(route)[0]
        x, t = median_time(lambda: scipy.linalg.solve_continuous_lyapunov(a.T, -q), args.min_time)
        row["scipy_ms"] = t; row["scipy_res"] = residual(a, q, x)
        if slycot is not None:
            def sb03md():
                x, scale = slycot.sb03md(n, -q.copy(), a.copy(), np.zeros((n, n)), 'C', job='X', fact='N', trana='N')[:2]
                return x / scale
            x, t = median_time(sb03md, args.min_time)
            row["slicot_ms"] = t; row["slicot_res"] = residual(a, q, x)
        rows.append(row)
        print(json.dumps(row), flush=True)
    print("\n   n  flexspace (ms)  route  Schur route (ms)  SciPy (ms)  SB03MD (ms)  flexspace/SB03MD  residuals flexspace / Schur route / SciPy / SB03MD")
    for w in rows:
        print(f"{w['n']:4d}  {w['flexspace_auto_ms']:12.2f}  {w['flexspace_auto_route']:>6}  {w['flexspace_schur_ms']:14.2f}  {w['scipy_ms']:10.2f}  "
              f"{w.get('slicot_ms', float('nan')):10.2f}  {w['flexspace_auto_ms'] / w.get('slicot_ms', float('nan')):15.2f}   "
              f"{w['flexspace_auto_res']:.1e} / {w['flexspace_schur_res']:.1e} / {w['scipy_res']:.1e} / {w.get('slicot_res', float('nan')):.1e}")

if __name__ == "__main__":
    main()
