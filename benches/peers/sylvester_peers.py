"""Sylvester equation A X + X B = C side by side: flexspace `sylvester` (sign function when A
and B are both stable, checked, else a Schur route) beside SciPy's solve_sylvester (LAPACK
Schur forms + trsyl) and SLICOT's SB04MD (slycot, Hessenberg-Schur), on identical seeded
problems written as Matrix Market files. Two spectra: A and B both stable (the sign route's
case, as in the Gramian and Newton equations), and B with a mixed spectrum (flexspace's
automatic route then declines its sign route and solves by Hessenberg-Schur, or by
Bartels-Stewart above order 300). Prints
medians (ms) of the solve alone (flexspace's own timing of the kernel, file reading excluded;
the peers timed in Python around the call), ratios, and the relative residual of each answer by
one definition computed here in NumPy. Peers are yardsticks, never runtime dependencies."""
import argparse, json, os, subprocess
import numpy as np
import scipy.io, scipy.linalg
from timing import median_time

def residual(a, b, c, x):
    res = a @ x + x @ b - c
    nx = np.linalg.norm(x)
    return np.linalg.norm(res) / (np.linalg.norm(a) * nx + nx * np.linalg.norm(b) + np.linalg.norm(c))

def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[100, 200, 400, 800])
    p.add_argument("--mixed-max-n", type=int, default=800, help="largest order of the mixed-spectrum rows")
    p.add_argument("--min-time", type=float, default=0.3)
    p.add_argument("--threads", type=int, default=1, help="flexspace --threads (the peers' BLAS threads: OPENBLAS_NUM_THREADS of the environment)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    try:
        import slycot
    except ImportError:
        slycot = None
    rows = []
    for spectrum in ["stable", "mixed"]:
        for n in args.sizes:
            if spectrum == "mixed" and n > args.mixed_max_n:
                continue
            rng = np.random.default_rng(4000 + n + (1 if spectrum == "mixed" else 0))
            m = n  # square C: A and B of one order
            # A stable (spectrum in the disc of radius ~1 about -1.5); B stable likewise, or
            # (mixed) a standard normal matrix over sqrt(n) shifted by +0.3 (eigenvalues on both sides)
            a = rng.standard_normal((m, m)) / np.sqrt(m) - 1.5 * np.eye(m)
            if spectrum == "stable":
                b = rng.standard_normal((n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
            else:
                b = rng.standard_normal((n, n)) / np.sqrt(n) + 0.3 * np.eye(n)
            c = rng.standard_normal((m, n))
            fa, fb, fc = (f"{args.out}/{w}_{spectrum}{n}.mtx" for w in "abc")
            scipy.io.mmwrite(fa, a); scipy.io.mmwrite(fb, b); scipy.io.mmwrite(fc, c)
            row = {"spectrum": spectrum, "n": n}
            for method in ["auto", "schur"]:
                ts, x, route = [], None, None
                for _ in range(5 if n <= 200 else 3):
                    out = subprocess.run([args.flexspace, "sylvester", "--a", fa, "--b", fb, "--c", fc, "--method", method, "--json", "--threads", str(args.threads)],
                                         check=True, capture_output=True, text=True).stdout
                    v = json.loads(out); ts.append(v["timings_ms"]["solve"]); x = np.array(v["x"]); route = v["route"]
                row[f"flexspace_{method}_ms"] = float(np.median(ts))
                row[f"flexspace_{method}_res"] = residual(a, b, c, x)
                row[f"flexspace_{method}_route"] = list(route)[0]
            x, t = median_time(lambda: scipy.linalg.solve_sylvester(a, b, c), args.min_time)
            row["scipy_ms"] = t; row["scipy_res"] = residual(a, b, c, x)
            if slycot is not None:
                x, t = median_time(lambda: slycot.sb04md(m, n, a.copy(), b.copy(), c.copy()), args.min_time)
                row["slicot_ms"] = t; row["slicot_res"] = residual(a, b, c, x)
            rows.append(row)
            print(json.dumps(row), flush=True)
    print("\nspectrum    n  flexspace (ms)  route  Schur route (ms)  SciPy (ms)  SB04MD (ms)  flexspace/SB04MD  flexspace/SciPy  residuals flexspace / Schur route / SciPy / SB04MD")
    for w in rows:
        sl = w.get('slicot_ms', float('nan'))
        print(f"{w['spectrum']:>8} {w['n']:4d}  {w['flexspace_auto_ms']:12.2f}  {w['flexspace_auto_route']:>6}  {w['flexspace_schur_ms']:14.2f}  {w['scipy_ms']:10.2f}  "
              f"{sl:10.2f}  {w['flexspace_auto_ms'] / sl:15.2f}  {w['flexspace_auto_ms'] / w['scipy_ms']:15.2f}   "
              f"{w['flexspace_auto_res']:.1e} / {w['flexspace_schur_res']:.1e} / {w['scipy_res']:.1e} / {w.get('slicot_res', float('nan')):.1e}")

if __name__ == "__main__":
    main()
