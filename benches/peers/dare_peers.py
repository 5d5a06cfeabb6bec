"""DARE side by side: flexspace `dare` (structured doubling + Newton-Hewer refinement) beside
SciPy's solve_discrete_are and SLICOT's SB02OD (slycot.sb02od, dico='D', generalized Schur
method), on identical seeded problems written as Matrix Market files (A standard normal over
sqrt(n), spectral radius about 1 with some eigenvalues outside the unit circle; m = n/10;
Q = I, R = I), then the DAREX examples with a closed-form X (forward errors). Prints sizes,
medians (ms) — flexspace's is the wall clock of the whole `flexspace dare --json` process
(start-up and file reading included: the command reports no kernel time), the peers' timed in
Python around the call — and the relative residual of each answer by one definition computed
here in NumPy. Peers are yardsticks, never runtime dependencies. Run with
OPENBLAS_NUM_THREADS=1."""
import argparse, json, os, subprocess, time
import numpy as np
import scipy.io, scipy.linalg
from timing import median_time

def residual(a, b, q, r, x):
    axb = a.T @ x @ b
    k = np.linalg.solve(r + b.T @ x @ b, axb.T)
    res = a.T @ x @ a - x - axb @ k + q
    nx = np.linalg.norm(x)
    den = np.linalg.norm(q) + np.linalg.norm(a) ** 2 * nx + nx + np.linalg.norm(axb) * np.linalg.norm(k)
    return np.linalg.norm(res) / den

def flexspace_dare(exe, files, runs):
    ts, x = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = subprocess.run([exe, "dare"] + files + ["--json"], check=True, capture_output=True, text=True).stdout
        ts.append(time.perf_counter() - t0)
        x = np.array(json.loads(out)["x"])
    return x, 1e3 * float(np.median(ts))

def write(path, m):
    scipy.io.mmwrite(path, m)
    return path

def darex_cases():
    """DAREX examples with closed-form X (Abels & Benner 1999; BB02AD), as src/control/darex.rs."""
    out = []
    a = np.array([[0, 1], [0, 0.]]); b = np.array([[0], [1.]])
    out.append(("1.3", a, b, np.array([[1, 2], [2, 4.]]), np.eye(1), np.array([[1, 2], [2, 2 + np.sqrt(5)]])))
    for r in [1e-6, 1.0, 1e6]:
        q = np.array([[9, 6], [6, 4.]])
        out.append((f"2.1 r={r:g}", np.array([[4, 3], [-4.5, -3.5]]), np.array([[1], [-1.]]), q,
                    np.array([[r]]), (1 + np.sqrt(1 + 4 * r)) / 2 * q))
    for e in [1e-6, 1.0, 1e6]:
        out.append((f"2.3 eps={e:g}", np.array([[0, e], [0, 0.]]), np.array([[0], [1.]]), np.eye(2), np.eye(1),
                    np.diag([1, 1 + e * e])))
    for e in [1e-6, 1.0, 1e6]:
        v = np.eye(3) - 2 / 3 * np.ones((3, 3))
        xd = [e * (a0 ** 2 + np.sqrt(a0 ** 4 + 4)) / 2 for a0 in (0, 1, 3)]
        out.append((f"2.4 eps={e:g}", v @ np.diag([0, 1, 3.]) @ v, np.eye(3), e * np.eye(3), e * np.eye(3),
                    v @ np.diag(xd) @ v))
    for tau in [1e2, 1e8]:
        t = 1 / tau; alpha, beta, r = 1 - t, t, 0.25
        a = np.zeros((4, 4)); a[0, 0] = alpha; a[1, 0] = a[2, 1] = a[3, 2] = 1
        b = np.zeros((4, 1)); b[0, 0] = beta
        q = np.zeros((4, 4)); q[3, 3] = 1
        tt = r * (alpha + 1) * (alpha - 1) + beta ** 2
        x = np.eye(4); x[0, 0] = (tt + np.sqrt(tt * tt + 4 * beta ** 2 * r)) / (2 * beta ** 2)
        out.append((f"2.5 tau={tau:g}", a, b, q, np.array([[r]]), x))
    for n in [5, 100]:
        a = np.diag(np.ones(n - 1), 1); b = np.zeros((n, 1)); b[-1] = 1
        out.append((f"4.1 n={n}", a, b, np.eye(n), np.eye(1), np.diag(np.arange(1, n + 1.))))
    return out

def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 200, 400])
    p.add_argument("--min-time", type=float, default=0.3)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    try:
        import slycot
    except ImportError:
        slycot = None
    rows = []
    for n in args.sizes:
        rng = np.random.default_rng(2000 + n)
        m = max(n // 10, 1)
        a = rng.standard_normal((n, n)) / np.sqrt(n); b = rng.standard_normal((n, m))
        q = np.eye(n); r = np.eye(m)
        files = ["--a", write(f"{args.out}/a{n}.mtx", a), "--b", write(f"{args.out}/b{n}.mtx", b)]
        row = {"n": n, "m": m, "rho_a": float(np.abs(np.linalg.eigvals(a)).max())}
        x, t = flexspace_dare(args.flexspace, files, 5 if n <= 100 else 3)
        row["flexspace_ms"] = t; row["flexspace_res"] = residual(a, b, q, r, x)
        x, t = median_time(lambda: scipy.linalg.solve_discrete_are(a, b, q, r), args.min_time)
        row["scipy_ms"] = t; row["scipy_res"] = residual(a, b, q, r, x)
        if slycot is not None:
            x, t = median_time(lambda: slycot.sb02od(n, m, a.copy(), b.copy(), q.copy(), r.copy(), 'D')[0], args.min_time)
            row["slicot_ms"] = t; row["slicot_res"] = residual(a, b, q, r, x)
        rows.append(row)
        print(json.dumps(row))
    print("\n   n   rho(A)  flexspace (ms, process)  SciPy (ms)  SB02OD (ms)  residuals flexspace / SciPy / SB02OD")
    for w in rows:
        print(f"{w['n']:4d}  {w['rho_a']:6.3f}  {w['flexspace_ms']:14.3f}  {w['scipy_ms']:14.3f}  "
              f"{w.get('slicot_ms', float('nan')):10.3f}   "
              f"{w['flexspace_res']:.1e} / {w['scipy_res']:.1e} / {w.get('slicot_res', float('nan')):.1e}")
    print("\nDAREX, forward error |X - X_exact|_F / |X_exact|_F: flexspace / SciPy / SB02OD")
    for name, a, b, q, r, xe in darex_cases():
        n, m = b.shape
        tag = name.replace(" ", "_").replace("=", "")
        files = ["--a", write(f"{args.out}/darex_{tag}_a.mtx", a), "--b", write(f"{args.out}/darex_{tag}_b.mtx", b),
                 "--q", write(f"{args.out}/darex_{tag}_q.mtx", q), "--r", write(f"{args.out}/darex_{tag}_r.mtx", r)]
        fe = lambda x: np.linalg.norm(x - xe) / np.linalg.norm(xe)
        try:
            xf, _ = flexspace_dare(args.flexspace, files, 1); f1 = f"{fe(xf):.1e}"
        except subprocess.CalledProcessError as e:
            f1 = "error"
        try:
            f2 = f"{fe(scipy.linalg.solve_discrete_are(a, b, q, r)):.1e}"
        except Exception:
            f2 = "error"
        f3 = "n/a"
        if slycot is not None:
            try:
                f3 = f"{fe(slycot.sb02od(n, m, a.copy(), b.copy(), q.copy(), r.copy(), 'D')[0]):.1e}"
            except Exception:
                f3 = "error"
        print(f"  {name:14s}  {f1:>8s} / {f2:>8s} / {f3:>8s}")

if __name__ == "__main__":
    main()
