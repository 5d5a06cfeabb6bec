"""CARE side by side: flexspace `lqr` (sign function + Newton refinement; Newton-Kleinman)
beside SciPy's solve_continuous_are and SLICOT's SB02MD (slycot.sb02md, Schur method) and
SB02OD (slycot.sb02od, generalized Schur method on the extended pencil), on identical seeded
problems written as Matrix Market files (m = n/10 or n/4 with --m-div). Prints sizes, medians (ms) of the
solve alone (flexspace's own timing of the kernel, file reading excluded; the peers timed in
Python around the call), ratios, and the relative residual of each answer by one definition
computed here in NumPy. Peers are yardsticks, never runtime dependencies."""
import argparse, json, os, subprocess
import numpy as np
import scipy.io, scipy.linalg
from timing import median_time

def residual(a, b, q, r, x):
    k = np.linalg.solve(r, b.T @ x)
    res = a.T @ x + x @ a - x @ b @ k + q
    den = np.linalg.norm(q) + 2 * np.linalg.norm(a) * np.linalg.norm(x) + np.linalg.norm(x @ b) * np.linalg.norm(k)
    return np.linalg.norm(res) / den

def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 200, 400])
    p.add_argument("--newton-max-n", type=int, default=200, help="skip Newton-Kleinman above this n (seconds a solve)")
    p.add_argument("--m-div", type=int, default=10, help="m = max(n / m_div, 1) inputs")
    p.add_argument("--scipy-max-n", type=int, default=400, help="skip SciPy above this n (tens of seconds a solve)")
    p.add_argument("--sb02od-max-n", type=int, default=400, help="skip SB02OD above this n (over a minute a solve at n = 800)")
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
        rng = np.random.default_rng(1000 + n + (0 if args.m_div == 10 else 7 * args.m_div))
        m = max(n // args.m_div, 1)
        a = rng.standard_normal((n, n)); b = rng.standard_normal((n, m))
        q = np.eye(n); r = np.eye(m)
        fa, fb = f"{args.out}/a{n}_m{m}.mtx", f"{args.out}/b{n}_m{m}.mtx"
        scipy.io.mmwrite(fa, a); scipy.io.mmwrite(fb, b)
        row = {"n": n, "m": m}
        for method, extra in [("sign", []), ("newton", ["--newton"])]:
            if method == "newton" and n > args.newton_max_n:
                row["flexspace_newton_ms"] = float("nan"); row["flexspace_newton_res"] = float("nan")
                continue
            ts, x = [], None
            for _ in range(5 if n <= 100 else 3):
                out = subprocess.run([args.flexspace, "lqr", "--a", fa, "--b", fb, "--json", "--threads", str(args.threads)] + extra,
                                     check=True, capture_output=True, text=True).stdout
                v = json.loads(out); ts.append(v["timings_ms"]["solve"]); x = np.array(v["x"])
            row[f"flexspace_{method}_ms"] = float(np.median(ts))
            row[f"flexspace_{method}_res"] = residual(a, b, q, r, x)
        if n <= args.scipy_max_n:
            x, t = median_time(lambda: scipy.linalg.solve_continuous_are(a, b, q, r), args.min_time)
            row["scipy_ms"] = t; row["scipy_res"] = residual(a, b, q, r, x)
        else:
            row["scipy_ms"] = float("nan"); row["scipy_res"] = float("nan")
        if slycot is not None:
            g = b @ np.linalg.solve(r, b.T)
            def sb02md():
                return slycot.sb02md(n, a.copy(), g.copy(), q.copy(), 'C')[0]
            x, t = median_time(sb02md, args.min_time)
            row["slicot_ms"] = t; row["slicot_res"] = residual(a, b, q, r, x)
            if n <= args.sb02od_max_n:
                x, t = median_time(lambda: slycot.sb02od(n, m, a.copy(), b.copy(), q.copy(), r.copy(), 'C')[0], args.min_time)
                row["sb02od_ms"] = t; row["sb02od_res"] = residual(a, b, q, r, x)
            else:
                row["sb02od_ms"] = float("nan"); row["sb02od_res"] = float("nan")
        rows.append(row)
        print(json.dumps(row))
    nan = float("nan")
    print("\n   n    m  flexspace sign (ms)  NK (ms)   SciPy (ms)  SB02MD (ms)  SB02OD (ms)  sign/SB02MD  residuals sign / NK / SciPy / SB02MD / SB02OD")
    for w in rows:
        print(f"{w['n']:4d} {w['m']:4d}  {w['flexspace_sign_ms']:12.3f}  {w['flexspace_newton_ms']:10.3f}  {w['scipy_ms']:10.3f}  "
              f"{w.get('slicot_ms', nan):10.3f}  {w.get('sb02od_ms', nan):10.3f}  {w['flexspace_sign_ms'] / w.get('slicot_ms', nan):10.2f}   "
              f"{w['flexspace_sign_res']:.1e} / {w['flexspace_newton_res']:.1e} / {w['scipy_res']:.1e} / {w.get('slicot_res', nan):.1e} / {w.get('sb02od_res', nan):.1e}")

if __name__ == "__main__":
    main()
