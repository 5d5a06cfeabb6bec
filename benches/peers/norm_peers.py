"""System norms and frequency response side by side: `flexspace norm` (H-infinity by the
level-set iteration on the Hamiltonian, faer's dense eigensolver) beside SLICOT's AB13DD
(slycot; the structure-preserving symplectic method, the routine python-control's `linfnorm`
calls), and `flexspace freqresp` (Laub's Hessenberg method) beside python-control's
`frequency_response` (SLICOT TB05AD when slycot is installed) and a NumPy dense solve per
frequency, on identical seeded models written as Matrix Market files (m = p = 2): a random
stable A (spectrum about -1.5) and a lightly damped modal model (n/2 modes, frequencies 1 to
100 rad/s, damping 0.005, in block-diagonal first-order form). Medians (ms) of the computation
alone (flexspace's own timing, file reading excluded; the peers timed in Python around the
call). Accuracy: the two H-infinity values' relative difference, and sigma_max(G(jw)) at each
one's peak frequency computed here in NumPy (a value of the function: the larger is the better
peak); for the response, the largest relative difference from the NumPy solve. Peers are
yardsticks, never runtime dependencies."""
import argparse, json, os, subprocess
import numpy as np
import scipy.io
from timing import median_time


def model(kind, n, seed):
    rng = np.random.default_rng(seed)
    m = p = 2
    if kind == "random":
        a = rng.standard_normal((n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
    else:
        k = n // 2
        w = np.logspace(0, 2, k)
        a = np.zeros((n, n))
        for i in range(k):
            a[2 * i, 2 * i + 1] = 1.0
            a[2 * i + 1, 2 * i] = -w[i] ** 2
            a[2 * i + 1, 2 * i + 1] = -2 * 0.005 * w[i]
    b = rng.standard_normal((n, m)); c = rng.standard_normal((p, n)); d = np.zeros((p, m))
    return a, b, c, d


def gain(a, b, c, d, w):
    return np.linalg.norm(c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + d, 2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexspace", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 200, 400, 800])
    ap.add_argument("--min-time", type=float, default=0.3)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    import slycot
    import control
    hrows, frows = [], []
    for kind in ["random", "modal"]:
        for n in args.sizes:
            a, b, c, d = model(kind, n, 7000 + n)
            m, p = b.shape[1], c.shape[0]
            fa, fb, fc = (f"{args.out}/{kind}_{x}{n}.mtx" for x in "abc")
            scipy.io.mmwrite(fa, a); scipy.io.mmwrite(fb, b); scipy.io.mmwrite(fc, c)
            row = {"model": kind, "n": n}
            ts, v = [], None
            for _ in range(5 if n <= 200 else 3):
                out = subprocess.run([args.flexspace, "norm", "--a", fa, "--b", fb, "--c", fc, "--json"],
                                     check=True, capture_output=True, text=True).stdout
                v = json.loads(out); ts.append(v["timings_ms"]["hinf"])
            row["flexspace_ms"] = float(np.median(ts))
            row["flexspace_hinf"] = v["hinf"]; row["flexspace_peak"] = v["peak_frequency"]
            row["iterations"] = v["iterations"]

            def ab13dd():
                return slycot.ab13dd('C', 'I', 'N', 'Z', n, m, p, a.copy(), np.eye(n), b.copy(), c.copy(), d.copy(), tol=1e-10)
            (gpeak, fpeak), t = median_time(ab13dd, args.min_time)
            row["slicot_ms"] = t
            row["slicot_hinf"] = float(gpeak); row["slicot_peak"] = float(fpeak)
            row["rel_diff"] = abs(row["flexspace_hinf"] - row["slicot_hinf"]) / row["slicot_hinf"]
            row["flexspace_at_peak"] = gain(a, b, c, d, row["flexspace_peak"]) if row["flexspace_peak"] is not None else float("nan")
            row["slicot_at_peak"] = gain(a, b, c, d, row["slicot_peak"])
            hrows.append(row)
            print(json.dumps(row), flush=True)

            # the response on 200 frequencies spanning the poles
            omegas = np.logspace(-2, 3, 200)
            fr = {"model": kind, "n": n}
            ts = []
            for _ in range(5 if n <= 200 else 3):
                out = subprocess.run([args.flexspace, "freqresp", "--a", fa, "--b", fb, "--c", fc, "--from", "1e-2",
                                      "--to", "1e3", "--points", "200", "--json"], check=True, capture_output=True, text=True).stdout
                v = json.loads(out); ts.append(v["timings_ms"]["solve"])
            fr["flexspace_ms"] = float(np.median(ts))
            gfs = np.array([[[x[0] + 1j * x[1] for x in r] for r in pt["g"]] for pt in v["response"]])
            ws = np.array([pt["omega"] for pt in v["response"]])
            sys = control.ss(a, b, c, d)
            resp, t = median_time(lambda: sys.frequency_response(ws), args.min_time)
            fr["control_ms"] = t
            gpc = np.moveaxis(np.asarray(resp.complex).reshape(p, m, len(ws)), 2, 0)
            gnp, t = median_time(lambda: np.array([c @ np.linalg.solve(1j * w * np.eye(n) - a, b) + d for w in ws]), args.min_time)
            fr["numpy_ms"] = t
            scale = np.array([np.linalg.norm(g, 2) for g in gnp])
            fr["flexspace_diff"] = float(max(np.linalg.norm(x - y, 2) / s for x, y, s in zip(gfs, gnp, scale)))
            fr["control_diff"] = float(max(np.linalg.norm(x - y, 2) / s for x, y, s in zip(gpc, gnp, scale)))
            frows.append(fr)
            print(json.dumps(fr), flush=True)
    print("\nH-infinity norm")
    print(" model      n  flexspace (ms)  AB13DD (ms)  flexspace/AB13DD  levels  |difference|/norm  peak w flexspace / AB13DD  sigma_max at the peak: flexspace / AB13DD")
    for w in hrows:
        print(f" {w['model']:7s} {w['n']:4d}  {w['flexspace_ms']:14.2f}  {w['slicot_ms']:11.2f}  {w['flexspace_ms'] / w['slicot_ms']:16.2f}  {w['iterations']:6d}  "
              f"{w['rel_diff']:17.1e}  {w['flexspace_peak']:.6g} / {w['slicot_peak']:.6g}  "
              f"{w['flexspace_at_peak']:.12e} / {w['slicot_at_peak']:.12e}")
    print("\nFrequency response, 200 frequencies")
    print(" model      n  flexspace (ms)  python-control (ms)  NumPy solves (ms)  flexspace/python-control  max rel. difference from NumPy: flexspace / python-control")
    for w in frows:
        print(f" {w['model']:7s} {w['n']:4d}  {w['flexspace_ms']:14.2f}  {w['control_ms']:19.2f}  {w['numpy_ms']:17.2f}  "
              f"{w['flexspace_ms'] / w['control_ms']:24.2f}  {w['flexspace_diff']:.1e} / {w['control_diff']:.1e}")


if __name__ == "__main__":
    main()
