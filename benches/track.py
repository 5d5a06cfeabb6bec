#!/usr/bin/env python3
"""Reads the criterion samples of one baseline, divides every bench's fastest sample (time per
iteration) by the reference kernel's (track/reference_matmul_256, measured in the same run) so
the machine's speed cancels — the fastest, not the median: on these VMs the samples of one
bench can step from 9 to 18 ms within a run as the host's load changes, and such noise only
ever slows a sample down —
prints each figure beside the last one recorded in benches/history.csv, and appends the new
figures (unless --no-append). --check fails (exit 1) when a normalised figure is more than
--limit times the last recorded one: a slowdown beyond what noise reaches. Stdlib only.

Called by benches/track.sh, which runs the benches first.
"""
import argparse
import csv
import datetime
import json
import os
import subprocess
import sys

REFERENCE = "track/reference_matmul_256"
FIELDS = ["commit", "date", "mode", "bench", "median_ns", "fastest_ns", "normalised"]


def estimates(criterion_dir, baseline):
    """{bench id: (median ns, fastest sample ns)} of every benchmark saved under the baseline."""
    out = {}
    for dirpath, _, files in os.walk(criterion_dir):
        if os.path.basename(dirpath) != baseline or "estimates.json" not in files:
            continue
        with open(os.path.join(dirpath, "estimates.json")) as f:
            median = json.load(f)["median"]["point_estimate"]
        with open(os.path.join(dirpath, "sample.json")) as f:
            s = json.load(f)
        fastest = min(t / i for t, i in zip(s["times"], s["iters"]))
        bench = os.path.relpath(os.path.dirname(dirpath), criterion_dir)
        out[bench] = (median, fastest)
    return out


def last_recorded(history):
    """{bench: last normalised figure} from the history file."""
    last = {}
    if os.path.exists(history):
        with open(history, newline="") as f:
            for row in csv.DictReader(f):
                last[row["bench"]] = float(row["normalised"])
    return last


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--criterion", required=True, help="the criterion output directory")
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--history", required=True)
    ap.add_argument("--mode", default="quick")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--limit", type=float, default=2.0)
    ap.add_argument("--no-append", action="store_true")
    a = ap.parse_args()
    est = estimates(a.criterion, a.baseline)
    if REFERENCE not in est:
        sys.exit(f"no {REFERENCE} in baseline {a.baseline} under {a.criterion}")
    ref = est[REFERENCE][1]
    last = last_recorded(a.history)
    commit = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    if dirty:
        commit += "+dirty"
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    print(f"baseline {a.baseline}, {commit}; reference {REFERENCE} = {ref / 1e3:.1f} us "
          "(fastest sample); normalised = fastest sample / the reference's")
    print(f"{'bench':<44} {'median':>12} {'fastest':>12} {'normalised':>11} {'last':>11} {'change':>8}")
    rows, slow = [], []
    for bench in sorted(est):
        med, fast = est[bench]
        norm = fast / ref
        prev = last.get(bench)
        change = f"{norm / prev:7.2f}x" if prev else "     new"
        unit = lambda t: f"{t / 1e6:9.3f} ms" if t >= 1e5 else f"{t / 1e3:9.1f} us"
        print(f"{bench:<44} {unit(med):>12} {unit(fast):>12} {norm:>11.4g} "
              f"{prev if prev else float('nan'):>11.4g} {change:>8}")
        rows.append({"commit": commit, "date": date, "mode": a.mode, "bench": bench,
                     "median_ns": f"{med:.1f}", "fastest_ns": f"{fast:.1f}",
                     "normalised": f"{norm:.6g}"})
        if prev and norm > a.limit * prev and bench != REFERENCE:
            slow.append(f"{bench}: {norm / prev:.2f}x the last recorded figure")
    if not a.no_append:
        new = not os.path.exists(a.history)
        with open(a.history, "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            if new:
                w.writeheader()
            w.writerows(rows)
        print(f"appended {len(rows)} rows to {a.history}")
    if a.check and slow:
        print(f"slower than {a.limit}x the last recorded figure:\n  " + "\n  ".join(slow))
        sys.exit(1)


if __name__ == "__main__":
    main()
