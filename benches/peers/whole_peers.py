#!/usr/bin/env python3
"""Whole processes side by side: `flexspace structure FILE --json` against a Python script doing
what a SciPy user does with the same file (`scipy.io.mmread`, `tocsr`, `structural_rank`,
`connected_components(connection='strong')`), each run as its own process under
`/usr/bin/time` (wall clock and peak resident memory), at 1 and 2 threads (flexspace
`--threads`; SciPy's reader, fast_matrix_market, through its PARALLELISM setting; BLAS plays no
part). flexspace does more in its run: it also computes the minimum number of dedicated inputs.
Answers compared: the term rank and the number of strongly connected blocks.

Run through ./run.sh or all.sh (the virtual environment and the build).
"""
import argparse
import json
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from peers import random_pattern  # noqa: E402

SCIPY = r'''
import json, sys, time
import scipy.io
import scipy.io._fast_matrix_market as fmm
from scipy.sparse.csgraph import connected_components, structural_rank
fmm.PARALLELISM = int(sys.argv[2])
t = time.perf_counter()
a = scipy.io.mmread(sys.argv[1])
read = time.perf_counter() - t
a = a.tocsr()
r = structural_rank(a)
k, _ = connected_components(a, directed=True, connection="strong")
print(json.dumps({"read_s": read, "term_rank": int(r), "blocks": int(k)}))
'''


def timed(cmd):
    """(wall seconds, peak MB, stdout) of one process under /usr/bin/time."""
    r = subprocess.run(["/usr/bin/time", "-f", "%e %M"] + cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed: {r.stderr[-2000:]}")
    wall, kb = r.stderr.strip().splitlines()[-1].split()
    return float(wall), int(kb) / 1024, r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexspace", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1_000_000])
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    script = os.path.join(a.out, "whole_scipy.py")
    with open(script, "w") as f:
        f.write(SCIPY)
    import scipy
    import scipy.io
    print(f"scipy {scipy.__version__}; best of {a.repeat} whole-process runs (wall clock); peak = "
          "peak resident memory of that run")
    print(f"{'case':<16} {'process':<34} {'threads':>7} {'read s':>8} {'whole s':>8} "
          f"{'peak MB':>8}  {'term rank':>9} {'blocks':>7}")
    results = []
    for n in a.sizes:
        path = os.path.join(a.out, f"whole_random_{n}.mtx")
        if not os.path.exists(path):
            scipy.io.mmwrite(path, random_pattern(n, 1))
        best = {}
        for threads in (1, 2):
            for who in ("scipy", "flexspace"):
                runs = []
                for _ in range(a.repeat):
                    if who == "scipy":
                        wall, mb, out = timed([sys.executable, script, path, str(threads)])
                        j = json.loads(out)
                        runs.append((wall, mb, j["read_s"], j["term_rank"], j["blocks"]))
                    else:
                        wall, mb, out = timed([a.flexspace, "structure", path, "--json",
                                               "--threads", str(threads)])
                        j = json.loads(out)
                        runs.append((wall, mb, j["timings"]["read"] / 1e3, j["term_rank"],
                                     len(j["blocks"])))
                best[(who, threads)] = min(runs)
        for threads in (1, 2):
            for who, label in (("scipy", "python: mmread + tocsr + csgraph"),
                               ("flexspace", "flexspace structure")):
                wall, mb, read, tr, blocks = best[(who, threads)]
                print(f"{'random n=' + str(n):<16} {label:<34} {threads:>7} {read:>8.2f} "
                      f"{wall:>8.2f} {mb:>8.0f}  {tr:>9} {blocks:>7}")
                results.append({"n": n, "who": who, "threads": threads, "read_s": read,
                                "whole_s": wall, "peak_mb": mb, "term_rank": tr, "blocks": blocks})
        for threads in (1, 2):
            s, f = best[("scipy", threads)], best[("flexspace", threads)]
            same = "same answers" if (s[3], s[4]) == (f[3], f[4]) else "ANSWERS DIFFER"
            print(f"{'random n=' + str(n):<16} {'scipy / flexspace':<34} {threads:>7} "
                  f"{s[2] / f[2]:>7.2f}x {s[0] / f[0]:>7.2f}x {s[1] / f[1]:>7.2f}x  {same}")
    with open(os.path.join(a.out, "whole.json"), "w") as f:
        json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
