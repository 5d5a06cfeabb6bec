"""CAREX forward errors side by side: the examples of the CAREX collection (Abels & Benner
1999; SLICOT BB01AD) whose solution is known in closed form, over their parameter ranges,
solved by flexspace `care` (sign, schur, newton), SciPy's solve_continuous_are and SLICOT's
SB02MD and SB02OD (slycot). The data are written as Matrix Market with every digit, so each
solver sees the same doubles; the reference X is the stabilizing solution of those doubles,
computed here in 60-digit arithmetic (mpmath): Newton–Kleinman started from the closed form
evaluated at the data's parameter, each step's Lyapunov equation solved through its Kronecker
form, until the step is below 10^-40. Forward error = ||X - X*||_F / ||X*||_F. Peers are
yardsticks, never runtime dependencies."""
import argparse, json, math, os, subprocess
import numpy as np
import scipy.linalg
import mpmath as mp

mp.mp.dps = 60


def mtx(path, m):
    """Matrix Market array file with the shortest round-trip digits (repr)."""
    m = np.atleast_2d(np.asarray(m, dtype=float))
    with open(path, "w") as f:
        f.write("%%MatrixMarket matrix array real general\n")
        f.write(f"{m.shape[0]} {m.shape[1]}\n")
        for j in range(m.shape[1]):
            for i in range(m.shape[0]):
                f.write(repr(float(m[i, j])) + "\n")
    return path


def cases():
    """(name, parameter, A, B, Q, R, closed-form X) as BB01AD builds them."""
    out = []
    # 1.1 (Laub 1979, Ex. 1)
    out.append(("1.1", "", np.array([[0, 1], [0, 0.]]), np.array([[0], [1.]]), np.diag([1, 2.]), np.eye(1),
                lambda: mp.matrix([[2, 1], [1, 2]])))
    # 1.2 (Laub 1979, Ex. 2)
    t = 1 + mp.sqrt(2)
    out.append(("1.2", "", np.array([[4, 3], [-4.5, -3.5]]), np.array([[1], [-1.]]), np.array([[9, 6], [6, 4.]]), np.eye(1),
                lambda t=t: mp.matrix([[9 * t, 6 * t], [6 * t, 4 * t]])))
    # 2.1 (Arnold/Laub 1984, Ex. 1): unstabilizable as eps -> 0
    for e in [1.0, 1e-2, 1e-4, 1e-6]:
        def x21(e=mp.mpf(e)):
            s = mp.sqrt(1 + e * e)
            x12 = 1 / (2 + s)
            return mp.matrix([[(1 + s) / e / e, x12], [x12, (1 - e * x12) * (1 + e * x12) / 4]])
        out.append(("2.1", f"eps = {e:g}", np.diag([1, -2.]), np.array([[e], [0.]]), np.ones((2, 2)), np.eye(1), x21))
    # 2.3 (Kenney/Laub/Wette 1989, Ex. 2): ill conditioned as eps -> oo
    for e in [1.0, 1e2, 1e4, 1e6, 1e7]:
        def x23(e=mp.mpf(e)):
            s = mp.sqrt(1 + 2 * e)
            return mp.matrix([[s / e, 1], [1, s]])
        out.append(("2.3", f"eps = {e:g}", np.array([[0, e], [0, 0.]]), np.array([[0], [1.]]), np.eye(2), np.eye(1), x23))
    # 2.4 (Bai/Qian 1994): ill-conditioned Hamiltonian as eps -> 0
    for e in [1.0, 1e-2, 1e-4, 1e-6, 1e-7]:
        def x24(e=mp.mpf(e)):
            t = e + 1
            x11 = (2 * t + mp.sqrt(2) * (mp.sqrt(t * t + 1) + e)) / 2
            x12 = x11 / (x11 - t)
            return mp.matrix([[x11, x12], [x12, x11]])
        out.append(("2.4", f"eps = {e:g}", np.array([[1 + e, 1], [1, 1 + e]]), np.eye(2), e * e * np.eye(2), np.eye(2), x24))
    # 2.5 (Laub 1992): Hamiltonian eigenvalues +/- eps +/- i
    for e in [1.0, 1e-2, 1e-4, 1e-6]:
        out.append(("2.5", f"eps = {e:g}", np.array([[3 - e, 1], [4, 2 - e]]), np.array([[1], [1.]]),
                    np.array([[4 * e - 11, 2 * e - 5], [2 * e - 5, 2 * e - 2]]), np.eye(1),
                    lambda: mp.matrix([[2, 1], [1, 1]])))
    # 2.6 (Petkov et al. 1987): increasingly badly scaled Hamiltonian as eps -> oo
    v = np.eye(3) - 2.0 / 3.0 * np.ones((3, 3))
    for e in [1.0, 1e2, 1e4, 1e6]:
        def x26(e=mp.mpf(e)):
            vm = mp.matrix(3, 3)
            for i in range(3):
                for j in range(3):
                    vm[i, j] = (1 if i == j else 0) - mp.mpf(2) / 3
            t = e * e
            d = mp.diag([t + mp.sqrt(t * t + 1), 2 * t + mp.sqrt(4 * t * t + e), 3 * t + e * mp.sqrt(9 * t + 1)])
            return vm * d * vm
        a = v @ np.diag([e, 2 * e, 3 * e]) @ v
        q = v @ np.diag([1 / e, 1, e]) @ v
        out.append(("2.6", f"eps = {e:g}", a, np.eye(3), q, e * np.eye(3), x26))
    # 3.2 (Laub 1979, Ex. 5): circulant, X circulant with known eigenvalues
    for n in [16, 32]:
        a = -2 * np.eye(n) + np.eye(n, k=1) + np.eye(n, k=-1)
        a[0, n - 1] = a[n - 1, 0] = 1
        def x32(n=n):
            th = 2 * mp.pi / n
            lam = [-2 + 2 * mp.cos(th * k) for k in range(n)]
            xk = [l + mp.sqrt(l * l + 1) for l in lam]
            col = [mp.fsum(xk[k] * mp.cos(th * k * j) for k in range(n)) / n for j in range(n)]
            return mp.matrix([[col[(i - j) % n] for j in range(n)] for i in range(n)])
        out.append(("3.2", f"n = {n}", a, np.eye(n), np.eye(n), np.eye(n), x32))
    return out


def to_mp(m):
    return mp.matrix([[mp.mpf(float(v)) for v in row] for row in np.atleast_2d(m)])


def reference(a, b, q, r, x0):
    """The stabilizing solution of the double data, by Newton–Kleinman in mpmath from x0."""
    A, B, Q, R = to_mp(a), to_mp(b), to_mp(q), to_mp(r)
    n = A.rows
    G = B * mp.inverse(R) * B.T
    X = x0
    for _ in range(60):
        ak = A - G * X
        # (ak)^T N + N ak = -Res(X) through the Kronecker form
        res = A.T * X + X * A - X * G * X + Q
        K = mp.matrix(n * n, n * n)
        for i in range(n):
            for j in range(n):
                for k in range(n):
                    K[i * n + j, k * n + j] += ak[k, i]
                    K[i * n + j, i * n + k] += ak[k, j]
        rhs = mp.matrix([-res[i, j] for i in range(n) for j in range(n)])
        d = mp.lu_solve(K, rhs)
        step = mp.matrix(n, n)
        for i in range(n):
            for j in range(n):
                step[i, j] = d[i * n + j]
        X = X + step
        X = (X + X.T) / 2
        if mp.mnorm(step, 'f') <= mp.mpf(10) ** -40 * mp.mnorm(X, 'f'):
            break
    ev = mp.eig(A - G * X, left=False, right=False)
    assert max(mp.re(z) for z in ev) < 0, "reference not stabilizing"
    return X


def fwd(x, ref):
    d = to_mp(x) - ref
    return float(mp.mnorm(d, 'f') / mp.mnorm(ref, 'f'))


def flexspace(exe, files, method):
    r = subprocess.run([exe, "care"] + files + ["--method", method, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1][:60] if r.stderr.strip() else "failed"
    return np.array(json.loads(r.stdout)["x"]), None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--flexspace", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    try:
        import slycot
    except ImportError:
        slycot = None
    cols = ["sign", "schur", "newton", "scipy", "sb02md", "sb02od"]
    rows = []
    for k, (name, par, a, b, q, r, closed) in enumerate(cases()):
        n, m = b.shape
        base = f"{args.out}/c{k}"
        files = ["--a", mtx(base + "a.mtx", a), "--b", mtx(base + "b.mtx", b),
                 "--q", mtx(base + "q.mtx", q), "--r", mtx(base + "r.mtx", r)]
        ref = closed() if name == "3.2" else reference(a, b, q, r, closed())
        row = {"case": name, "parameter": par, "n": n}
        for method in ["sign", "schur", "newton"]:
            x, err = flexspace(args.flexspace, files, method)
            row[method] = fwd(x, ref) if x is not None else err
        try:
            row["scipy"] = fwd(scipy.linalg.solve_continuous_are(a, b, q, r), ref)
        except Exception as e:  # noqa: BLE001 - a peer's failure is a table entry
            row["scipy"] = type(e).__name__
        if slycot is not None:
            g = b @ np.linalg.solve(r, b.T)
            try:
                row["sb02md"] = fwd(slycot.sb02md(n, a.copy(), g.copy(), q.copy(), 'C')[0], ref)
            except Exception as e:  # noqa: BLE001
                row["sb02md"] = type(e).__name__
            try:
                row["sb02od"] = fwd(slycot.sb02od(n, m, a.copy(), b.copy(), q.copy(), r.copy(), 'C')[0], ref)
            except Exception as e:  # noqa: BLE001
                row["sb02od"] = type(e).__name__
        rows.append(row)
        print(json.dumps(row), flush=True)

    def cell(v):
        return f"{v:9.1e}" if isinstance(v, float) else f"{str(v)[:9]:>9}"
    print("\nForward errors ||X - X*||_F / ||X*||_F (X* in 60 digits for the data as given); "
          "'best' = flexspace sign <= min(SciPy, SB02MD, SB02OD)")
    print(f"{'case':5} {'parameter':12} {'n':>3}  " + " ".join(f"{c:>9}" for c in cols) + "  best")
    for w in rows:
        peers = [w.get(c) for c in ["scipy", "sb02md", "sb02od"] if isinstance(w.get(c), float)]
        best = isinstance(w["sign"], float) and (not peers or w["sign"] <= min(peers))
        print(f"{w['case']:5} {w['parameter']:12} {w['n']:3d}  " + " ".join(cell(w.get(c, float('nan'))) for c in cols)
              + ("  yes" if best else "  no"))


if __name__ == "__main__":
    main()
