#!/usr/bin/env python3
"""Side-by-side timings of flexspace and SciPy on identical inputs.

Writes seeded random patterns (about 5 nonzeros a row) and an adversarial chain as Matrix
Market files, times SciPy's csgraph kernels on the loaded matrix (kernel time only, best of
--repeat), runs `flexspace structure FILE --json` on the same file and reads its per-stage
kernel timings (file reading excluded), and prints the ratios. Results also go to out/peers.json.

Run through ./run.sh, which sets up the virtual environment and builds flexspace.
"""
import argparse
import json
import os
import subprocess
import time

import numpy as np
import scipy
import scipy.io
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, structural_rank


def random_pattern(n, seed):
    rng = np.random.default_rng(seed)
    rows = np.repeat(np.arange(n), 5)
    cols = rng.integers(0, n, size=5 * n)
    a = sp.csr_matrix((np.ones(5 * n), (rows, cols)), shape=(n, n))
    a.sum_duplicates()
    a.data[:] = 1.0
    return a


def adversarial_chain(n):
    rows = np.concatenate([np.arange(n - 1), np.arange(n - 1), [n - 1]])
    cols = np.concatenate([np.arange(n - 1), np.arange(1, n), [0]])
    return sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))


def same_partition(blocks, labels):
    """Whether flexspace's blocks are exactly SciPy's components (one label per block, no label twice)."""
    seen = set()
    for b in blocks:
        lab = labels[np.asarray(b, dtype=np.int64)]
        if len(lab) == 0 or (lab != lab[0]).any() or int(lab[0]) in seen:
            return False
        seen.add(int(lab[0]))
    return sum(len(b) for b in blocks) == len(labels)


def best_of(f, repeat):
    best = float("inf")
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best * 1e3, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexspace", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = []
    print(f"scipy {scipy.__version__}, numpy {np.__version__}; times in ms, best of {args.repeat}")
    print(f"{'case':<22} {'kernel':<10} {'scipy':>10} {'flexspace':>10} {'ratio':>8}  check")
    for n in args.sizes:
        for name, a in [(f"random n={n}", random_pattern(n, 42)), (f"chain n={n}", adversarial_chain(n))]:
            path = os.path.join(args.out, name.replace(" ", "_").replace("=", "") + ".mtx")
            scipy.io.mmwrite(path, a, field="pattern")
            t_rank, rank = best_of(lambda: structural_rank(a), args.repeat)
            t_scc, (ncomp, labels) = best_of(lambda: connected_components(a, directed=True, connection="strong"), args.repeat)
            fx = None
            for _ in range(args.repeat):
                r = subprocess.run([args.flexspace, "structure", path, "--json"], capture_output=True, text=True, check=True)
                j = json.loads(r.stdout)
                if fx is None:
                    fx = j
                else:
                    for k in ("scc", "term_rank"):
                        fx["timings"][k] = min(fx["timings"][k], j["timings"][k])
            ok_rank = fx["term_rank"] == rank
            ok_scc = len(fx["blocks"]) == ncomp and same_partition(fx["blocks"], labels)
            for kernel, ts, tf, ok in [("term_rank", t_rank, fx["timings"]["term_rank"], ok_rank),
                                       ("scc", t_scc, fx["timings"]["scc"], ok_scc)]:
                ratio = ts / tf if tf > 0 else float("inf")
                print(f"{name:<22} {kernel:<10} {ts:>10.2f} {tf:>10.2f} {ratio:>7.1f}x  {'same answer' if ok else 'DIFFERENT ANSWER'}")
                results.append(dict(case=name, n=n, nnz=int(a.nnz), kernel=kernel, scipy_ms=ts,
                                    flexspace_ms=tf, ratio=ratio, same_answer=bool(ok)))
    with open(os.path.join(args.out, "peers.json"), "w") as f:
        json.dump(results, f, indent=1)
    if not all(r["same_answer"] for r in results):
        raise SystemExit("flexspace and SciPy disagree")


if __name__ == "__main__":
    main()
