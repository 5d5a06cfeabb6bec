"""Pole placement side by side: flexspace `place` (KNV method 0 with Tits-Yang pair steps)
beside SciPy's place_poles (YT, its default) and, for real poles, KNV0, on identical seeded
problems written as Matrix Market files (poles as `re im` lines). Prints sizes, medians (ms) of
the solve alone (flexspace's own timing, file reading excluded; SciPy timed in Python around
the call), and the quality of each answer measured here in NumPy by one definition: cond2 of
the unit-column eigenvector matrix of A - BK and the largest distance of its eigenvalues
from the requested ones. Peers are yardsticks, never runtime dependencies."""
import argparse, json, os, subprocess, time, warnings
import numpy as np
import scipy.io, scipy.signal

def quality(a, b, k, poles):
    w, v = np.linalg.eig(a - b @ k)
    v = v / np.linalg.norm(v, axis=0)
    used = np.zeros(len(w), bool); err = 0.0
    for p in poles:
        d = np.abs(w - p); d[used] = np.inf; j = int(np.argmin(d)); used[j] = True
        err = max(err, d[j] / max(1.0, abs(p)))
    return float(np.linalg.cond(v)), float(err)

def best_of(f, min_time):
    ts = []
    t_end = time.perf_counter() + min_time
    while True:
        t0 = time.perf_counter(); out = f(); ts.append(time.perf_counter() - t0)
        if time.perf_counter() > t_end and (len(ts) >= 3 or min_time == 0.0):
            return out, 1e3 * float(np.median(ts))

def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 50, 100])
    p.add_argument("--inputs", default="n/10", help="m as n/10, n/4 or a number")
    p.add_argument("--complex", action="store_true", help="lightly damped conjugate pairs instead of A's mirrored spectrum")
    p.add_argument("--scipy-max-n", type=int, default=100, help="skip SciPy above this n (YT is O(n^5): minutes at n = 100)")
    p.add_argument("--min-time", type=float, default=0.3)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for n in args.sizes:
        rng = np.random.default_rng(2000 + n)
        m = max(n // 10, 2) if args.inputs == "n/10" else max(n // 4, 2) if args.inputs == "n/4" else int(args.inputs)
        a = rng.standard_normal((n, n)); b = rng.standard_normal((n, m))
        if args.complex:
            h = n // 2
            re = -0.05 * (1 + np.arange(h)); im = 1.0 + np.arange(h)
            poles = np.concatenate([re + 1j * im, re - 1j * im] + ([np.array([-1.0])] if n % 2 else []))
        else:
            # A's spectrum mirrored into the left half plane and shifted by 0.5: a request a
            # designer would make (moving every mode a little), well conditioned for KNV
            lam = np.linalg.eigvals(a)
            poles = -np.abs(lam.real) - 0.5 + 1j * lam.imag
            poles = np.where(np.abs(poles.imag) < 1e-12, poles.real, poles)
        fa, fb, fp = f"{args.out}/a{n}.mtx", f"{args.out}/b{n}.mtx", f"{args.out}/p{n}.txt"
        scipy.io.mmwrite(fa, a); scipy.io.mmwrite(fb, b)
        with open(fp, "w") as f:
            for z in poles:
                f.write(f"{float(np.real(z))!r} {float(np.imag(z))!r}\n")
        row = {"n": n, "m": m}
        ts = []
        for _ in range(5 if n <= 100 else 3):
            out = subprocess.run([args.flexspace, "place", "--a", fa, "--b", fb, "--poles", fp, "--json"],
                                 capture_output=True, text=True)
            if out.returncode != 0:
                row["flexspace_error"] = out.stderr.strip(); break
            v = json.loads(out.stdout); ts.append(v["timings_ms"]["solve"]); k = np.array(v["k"])
        if ts:
            row["flexspace_ms"] = float(np.median(ts)); row["flexspace_sweeps"] = v["sweeps"]
            row["flexspace_cond"], row["flexspace_err"] = quality(a, b, k, poles)
        methods = [] if n > args.scipy_max_n else ["YT"] + ([] if np.iscomplexobj(poles) else ["KNV0"])
        for meth in methods:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res, t = best_of(lambda: scipy.signal.place_poles(a, b, poles, method=meth), args.min_time if n <= 50 else 0.0)
            row[f"scipy_{meth}_ms"] = t
            row[f"scipy_{meth}_cond"], row[f"scipy_{meth}_err"] = quality(a, b, res.gain_matrix, poles)
        rows.append(row)
        print(json.dumps(row), flush=True)
    print("\n   n   m  flexspace (ms)  SciPy YT (ms)  ratio   cond2 flexspace / YT / KNV0      pole error flexspace / YT")
    nan = float("nan")
    for w in rows:
        print(f"{w['n']:4d} {w['m']:3d}  {w.get('flexspace_ms', nan):12.2f}  {w.get('scipy_YT_ms', nan):12.2f}  "
              f"{w.get('flexspace_ms', nan) / w.get('scipy_YT_ms', nan):6.3f}   "
              f"{w.get('flexspace_cond', nan):.3e} / {w.get('scipy_YT_cond', nan):.3e} / {w.get('scipy_KNV0_cond', nan):.3e}   "
              f"{w.get('flexspace_err', nan):.1e} / {w.get('scipy_YT_err', nan):.1e}")

if __name__ == "__main__":
    main()
