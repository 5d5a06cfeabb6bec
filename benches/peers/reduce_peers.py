"""Balanced truncation side by side: `flexspace reduce` (square-root balanced truncation on
its Lyapunov solver) beside SLICOT's AB09AD (slycot; Hammarling's Cholesky-factor Lyapunov
solver, square-root method) and python-control's balanced_reduction, on identical seeded
stable models written as Matrix Market files (m = p = 2), reduced to order min(n/10, 10). Prints the medians (ms)
of the reduction alone (flexspace's own timing, file reading excluded; the peers timed in
Python around the call), the largest difference of the Hankel singular values from AB09AD's
(relative to sigma_1), and each reduced model's largest error ||G - G_r|| over a frequency
sweep computed here in NumPy beside the bound 2 sum_{i>r} sigma_i. Peers are yardsticks,
never runtime dependencies."""
import argparse, json, os, subprocess
import numpy as np
import scipy.io
from timing import median_time


def sweep_error(full, red, freqs):
    """max over the frequencies of the largest singular value of G(jw) - G_r(jw)."""
    def g(m, w):
        a, b, c, d = m
        return c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + d
    return max(np.linalg.norm(g(full, w) - g(red, w), 2) for w in freqs)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 200, 400])
    p.add_argument("--min-time", type=float, default=0.3)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    import slycot
    import control
    freqs = [0.0] + list(np.logspace(-3, 3, 60))
    rows = []
    for n in args.sizes:
        rng = np.random.default_rng(5000 + n)
        m = p_ = 2
        a = rng.standard_normal((n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
        b = rng.standard_normal((n, m)); c = rng.standard_normal((p_, n)); d = np.zeros((p_, m))
        r = min(max(n // 10, 1), 10)
        fa, fb, fc = (f"{args.out}/{x}{n}.mtx" for x in "abc")
        scipy.io.mmwrite(fa, a); scipy.io.mmwrite(fb, b); scipy.io.mmwrite(fc, c)
        row = {"n": n, "order": r}
        ts, v = [], None
        for _ in range(5 if n <= 200 else 3):
            out = subprocess.run([args.flexspace, "reduce", "--a", fa, "--b", fb, "--c", fc, "--order", str(r), "--json"],
                                 check=True, capture_output=True, text=True).stdout
            v = json.loads(out); ts.append(v["timings_ms"]["solve"])
        row["flexspace_ms"] = float(np.median(ts))
        fs = (np.array(v["a"]), np.array(v["b"]), np.array(v["c"]), np.array(v["d"]))
        hsv_fs = np.array(v["hankel_singular_values"])
        row["bound"] = v["error_bound"]
        row["flexspace_err"] = sweep_error((a, b, c, d), fs, freqs)

        def ab09ad():
            return slycot.ab09ad('C', 'B', 'N', n, m, p_, a.copy(), b.copy(), c.copy(), nr=r, tol=0.0)
        out, t = median_time(ab09ad, args.min_time)
        nr, ar, br, cr, hsv = out
        row["slicot_ms"] = t
        row["slicot_err"] = sweep_error((a, b, c, d), (ar, br, cr, d), freqs)
        row["hsv_diff"] = float(np.max(np.abs(hsv_fs - hsv)) / hsv[0])
        row["slicot_bound"] = float(2 * np.sum(hsv[r:]))

        sys = control.ss(a, b, c, d)
        red, t = median_time(lambda: control.balanced_reduction(sys, r), args.min_time)
        row["control_ms"] = t
        row["control_err"] = sweep_error((a, b, c, d), (red.A, red.B, red.C, red.D), freqs)
        rows.append(row)
        print(json.dumps(row), flush=True)
    print("\n   n    r  flexspace (ms)  AB09AD (ms)  python-control (ms)  flexspace/AB09AD  |sigma - sigma_AB09AD|/sigma_1  sweep error flexspace / AB09AD / python-control  bound")
    for w in rows:
        print(f"{w['n']:4d} {w['order']:4d}  {w['flexspace_ms']:14.2f}  {w['slicot_ms']:11.2f}  {w['control_ms']:19.2f}  "
              f"{w['flexspace_ms'] / w['slicot_ms']:16.2f}  {w['hsv_diff']:30.1e}  "
              f"{w['flexspace_err']:.3e} / {w['slicot_err']:.3e} / {w['control_err']:.3e}  {w['bound']:.3e}")


if __name__ == "__main__":
    main()
