#!/usr/bin/env python3
"""Numerical controllability of (A, B): flexspace beside NumPy/python-control and SLICOT.

Peers are oracles and yardsticks for the benchmark, never runtime dependencies of flexspace.

Cases (all seeded, so every run writes identical files):
  * random    -- A n x n and b n x 1 standard normal, n = 10, 20, 40, 80; controllable with
                 probability one, so the true controllable dimension is n;
  * timing    -- the same construction for n = 50, 100, 200, 400, for timing;
  * hidden    -- n1 controllable + n2 uncontrollable states,
                   A = [[A11, A12], [0, A22]],  B = [B1; 0],
                 with (A11, B1), A12, A22 standard normal, then hidden by a random orthogonal
                 similarity A <- Q A Q^T, B <- Q B; the true controllable dimension is n1.

Each case is written as Matrix Market array files A.mtx and B.mtx (17 significant digits) under
--out DIR/<case>/, with DIR/cases.json listing them. For each case the script times, best of a
repeat count scaled so each measurement takes at least --min-time seconds in all:
  * numpy:   np.linalg.matrix_rank(control.ctrb(A, B))  (Kalman matrix, SVD rank, default tol);
  * slycot:  slycot.ab01nd(n, m, A, B, jobz='I', tol=0.0)  -> ncont  (SLICOT AB01ND staircase,
             default tolerance);
  * flexspace (with --flexspace BINARY): `BINARY controllability --a A.mtx --b B.mtx --json --time-staircase`,
             its controllable_dim, and its own staircase timing (timings_ms.staircase) when the
             JSON carries one, else the wall time of the process.
It prints a markdown table and, with --json-out FILE, writes the same rows as JSON.

Usage: benches/peers/.venv/bin/python benches/peers/control_peers.py --out /tmp/ctrl_cases \
           [--flexspace target/release/flexspace] [--json-out FILE]
"""
import argparse
import json
import os
import subprocess
import time

import numpy as np
import scipy
import scipy.io

import control
import slycot

RANDOM_SIZES = [10, 20, 40, 80]
TIMING_SIZES = [50, 100, 200, 400]
HIDDEN_SPLITS = [(30, 10), (35, 5), (20, 20), (60, 20)]


# ----------------------------------------------------------------------------- cases

def random_pair(n, seed):
    rng = np.random.default_rng(seed)
    return rng.standard_normal((n, n)), rng.standard_normal((n, 1))


def random_orthogonal(n, rng):
    """Haar-distributed orthogonal matrix: QR of a normal matrix with the signs of R's diagonal fixed."""
    q, r = np.linalg.qr(rng.standard_normal((n, n)))
    return q * np.sign(np.diag(r))


def hidden_pair(n1, n2, seed):
    rng = np.random.default_rng(seed)
    n = n1 + n2
    a = np.zeros((n, n))
    a[:n1, :n1] = rng.standard_normal((n1, n1))
    a[:n1, n1:] = rng.standard_normal((n1, n2))
    a[n1:, n1:] = rng.standard_normal((n2, n2))
    b = np.zeros((n, 1))
    b[:n1] = rng.standard_normal((n1, 1))
    q = random_orthogonal(n, rng)
    return q @ a @ q.T, q @ b


def build_cases():
    """(name, family, A, B, true_dim or None) for every case, in table order."""
    cases = []
    for n in RANDOM_SIZES:
        a, b = random_pair(n, seed=1000 + n)
        cases.append((f"random_n{n}", "random", a, b, None))
    for n1, n2 in HIDDEN_SPLITS:
        a, b = hidden_pair(n1, n2, seed=2000 + 100 * n1 + n2)
        cases.append((f"hidden_n{n1 + n2}_{n1}+{n2}", "hidden", a, b, n1))
    for n in TIMING_SIZES:
        a, b = random_pair(n, seed=3000 + n)
        cases.append((f"timing_n{n}", "timing", a, b, None))
    return cases


def write_cases(cases, out):
    os.makedirs(out, exist_ok=True)
    listing = []
    for name, family, a, b, true_dim in cases:
        d = os.path.join(out, name)
        os.makedirs(d, exist_ok=True)
        pa, pb = os.path.join(d, "A.mtx"), os.path.join(d, "B.mtx")
        scipy.io.mmwrite(pa, a, precision=17, symmetry="general")
        scipy.io.mmwrite(pb, b, precision=17, symmetry="general")
        listing.append(dict(name=name, family=family, n=a.shape[0], m=b.shape[1],
                            true_dim=true_dim, a=os.path.abspath(pa), b=os.path.abspath(pb)))
    with open(os.path.join(out, "cases.json"), "w") as f:
        json.dump(listing, f, indent=1)
    return listing


# ----------------------------------------------------------------------------- peers

def best_of(f, min_time, min_repeat=3, max_repeat=100_000):
    """Best single time in ms of f(), rerun until the runs total at least min_time seconds."""
    best, total, repeat, out = float("inf"), 0.0, 0, None
    while repeat < min_repeat or (total < min_time and repeat < max_repeat):
        t = time.perf_counter()
        out = f()
        dt = time.perf_counter() - t
        best, total, repeat = min(best, dt), total + dt, repeat + 1
    return best * 1e3, out, repeat


def numpy_kalman_rank(a, b):
    return int(np.linalg.matrix_rank(control.ctrb(a, b)))


def slycot_ncont(a, b):
    n, m = b.shape
    # AB01ND overwrites a Fortran-ordered B (and A) in place: hand it fresh copies every call.
    out = slycot.ab01nd(n, m, np.array(a, order="F"), np.array(b, order="F"), jobz="I", tol=0.0)
    return int(out[2])


def run_peer(f, a, b, min_time):
    try:
        with np.errstate(all="ignore"):
            ms, val, rep = best_of(lambda: f(a, b), min_time)
        return dict(value=val, ms=ms, repeat=rep)
    except Exception as e:  # e.g. SVD of a Kalman matrix overflowed to inf
        return dict(value="error", ms=None, repeat=0, error=f"{type(e).__name__}: {e}")


def run_flexspace(binary, case, repeat):
    """Best of `repeat` runs of the CLI; its own staircase timing if reported, else wall time."""
    cmd = [binary, "controllability", "--a", case["a"], "--b", case["b"], "--json",
           "--time-staircase"]
    best = None
    for _ in range(repeat):
        t = time.perf_counter()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        except (OSError, subprocess.SubprocessError) as e:
            print(f"flexspace failed on {case['name']}: {e}")
            return dict(value="error", ms=None, timing_source=None, error=str(e))
        wall = (time.perf_counter() - t) * 1e3
        if r.returncode != 0:
            print(f"flexspace failed on {case['name']} (exit {r.returncode}):\n{r.stderr.strip()}")
            return dict(value="error", ms=None, timing_source=None, error=r.stderr.strip())
        try:
            j = json.loads(r.stdout)
            dim = j["controllable_dim"]
        except (ValueError, KeyError, TypeError) as e:
            print(f"flexspace output on {case['name']} unreadable ({e}):\n{r.stdout[:500]}\n{r.stderr.strip()}")
            return dict(value="error", ms=None, timing_source=None, error=f"bad JSON: {e}")
        timings = j.get("timings_ms") if isinstance(j.get("timings_ms"), dict) else {}
        if isinstance(timings.get("staircase"), (int, float)):
            ms, source = float(timings["staircase"]), "timings_ms.staircase"
        else:
            ms, source = wall, "process wall time"
        if best is None or ms < best["ms"]:
            best = dict(value=dim, ms=ms, timing_source=source, json=j)
    return best


# ----------------------------------------------------------------------------- report

def fmt(v, digits=3):
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="directory for the Matrix Market cases and cases.json")
    ap.add_argument("--flexspace", help="path to the flexspace binary (optional)")
    ap.add_argument("--json-out", help="write the table rows as JSON to this file")
    ap.add_argument("--min-time", type=float, default=0.2,
                    help="seconds each peer measurement runs in all (default 0.2)")
    ap.add_argument("--flexspace-repeat", type=int, default=3, help="runs of the flexspace CLI per case")
    args = ap.parse_args()

    listing = write_cases(build_cases(), args.out)
    matrices = {c["name"]: (scipy.io.mmread(c["a"]), scipy.io.mmread(c["b"])) for c in listing}

    rows = []
    for c in listing:
        # Peers read the same files flexspace reads, so all see identical bits.
        a, b = (np.asarray(x, dtype=float) for x in matrices[c["name"]])
        true_dim = c["true_dim"] if c["true_dim"] is not None else c["n"]
        row = dict(case=c["name"], family=c["family"], n=c["n"], m=c["m"], true_dim=true_dim,
                   numpy=run_peer(numpy_kalman_rank, a, b, args.min_time),
                   slycot=run_peer(slycot_ncont, a, b, args.min_time))
        if args.flexspace:
            row["flexspace"] = run_flexspace(args.flexspace, c, args.flexspace_repeat)
        rows.append(row)

    print(f"numpy {np.__version__}, scipy {scipy.__version__}, control {control.__version__}, "
          f"slycot {slycot.__version__}; times in ms, best of repeats totalling >= {args.min_time} s")
    print()
    head = ["case", "n", "true dim", "numpy Kalman rank", "slycot AB01ND ncont", "flexspace dim",
            "numpy ctrb+rank ms", "slycot ms", "flexspace staircase ms"]
    print("| " + " | ".join(head) + " |")
    print("|" + "|".join(["---"] + ["---:"] * (len(head) - 1)) + "|")

    def mark(v, t):
        return f"**{v}**" if isinstance(v, int) and v != t else fmt(v)

    for r in rows:
        fx = r.get("flexspace") or {}
        print("| " + " | ".join([
            r["case"], str(r["n"]), str(r["true_dim"]),
            mark(r["numpy"]["value"], r["true_dim"]), mark(r["slycot"]["value"], r["true_dim"]),
            mark(fx.get("value"), r["true_dim"]),
            fmt(r["numpy"]["ms"]), fmt(r["slycot"]["ms"]), fmt(fx.get("ms")),
        ]) + " |")
    print()
    print("Bold: differs from the true controllable dimension.")
    if any((r.get("flexspace") or {}).get("timing_source") == "process wall time" for r in rows):
        print("flexspace times are process wall time (no timings_ms.staircase in its JSON).")
    for r in rows:
        for peer in ("numpy", "slycot"):
            if r[peer].get("error"):
                print(f"{r['case']}: {peer} error: {r[peer]['error']}")

    if args.json_out:
        meta = dict(numpy=np.__version__, scipy=scipy.__version__, control=control.__version__,
                    slycot=slycot.__version__, min_time_s=args.min_time)
        with open(args.json_out, "w") as f:
            json.dump(dict(versions=meta, rows=rows), f, indent=1)


if __name__ == "__main__":
    main()
