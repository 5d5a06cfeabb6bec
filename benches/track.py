#!/usr/bin/env python3
"""Reads the criterion samples of one baseline, divides every bench's fastest sample (time per
iteration) by the reference kernel's (track/reference_matmul_256, measured in the same run) so
the machine's speed cancels — the fastest, not the median: on these VMs the samples of one
bench can step from 9 to 18 ms within a run as the host's load changes, and such noise only
ever slows a sample down —
prints each figure beside the last one recorded in benches/history.csv, and appends the new
figures (unless --no-append). Figures are compared within one machine class (CPU model and
widest vector unit: the reference product gains 4x from AVX-512 where a memory-bound kernel
gains little, so they do not carry across classes; a class with no record yet is only
printed). --check fails (exit 1) when a figure's change since the last one recorded on this
class is more than --limit times the run's common factor, the median change over the benches
(the reference itself moves by up to 1.4x between runs, and with it every normalised figure;
a kernel that slows down alone stands out). Stdlib only.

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
FIELDS = ["commit", "date", "mode", "bench", "median_ns", "fastest_ns", "normalised", "machine"]


def machine():
    """The machine class: CPU model and its widest vector unit (from /proc/cpuinfo)."""
    model, flags = "", set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key.strip() == "model name" and not model:
                    model = value.strip()
                elif key.strip() == "flags" and not flags:
                    flags = set(value.split())
    except OSError:
        import platform
        model = platform.processor() or platform.machine()
    simd = next((u for u, f in [("avx512", "avx512f"), ("avx2", "avx2"), ("neon", "asimd")]
                 if f in flags), "other")
    return f"{model} ({simd})"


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


def read_history(history):
    """The history's rows (rows written before the machine column have machine "")."""
    if not os.path.exists(history):
        return []
    with open(history, newline="") as f:
        return [{k: (v or "") for k, v in row.items()} for row in csv.DictReader(f)]


def last_recorded(rows, cls):
    """{bench: last normalised figure recorded on machine class cls}."""
    return {r["bench"]: float(r["normalised"]) for r in rows if r.get("machine", "") == cls}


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
    history = read_history(a.history)
    cls = machine()
    last = last_recorded(history, cls)
    commit = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    if dirty:
        commit += "+dirty"
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    print(f"baseline {a.baseline}, {commit}; machine {cls}; reference {REFERENCE} = "
          f"{ref / 1e3:.1f} us (fastest sample); normalised = fastest sample / the reference's")
    if not last:
        print("no figures recorded on this machine class yet: printed, not checked")
    print(f"{'bench':<44} {'median':>12} {'fastest':>12} {'normalised':>11} {'last':>11} {'change':>8}")
    rows, slow, changes = [], [], {}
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
                     "normalised": f"{norm:.6g}", "machine": cls})
        if prev and bench != REFERENCE:
            changes[bench] = norm / prev
    # the run's common factor: the median change over the benches (the reference itself moves
    # by up to 1.4x between runs on these VMs, and with it every normalised figure); a kernel
    # is slow when its change is beyond the limit times the common one
    common = sorted(changes.values())[len(changes) // 2] if len(changes) >= 3 else 1.0
    if changes:
        print(f"common factor of this run (median change): {common:.2f}x")
    for bench, ch in sorted(changes.items()):
        if ch > a.limit * common:
            slow.append(f"{bench}: {ch:.2f}x the last recorded figure, {ch / common:.2f}x the run's common factor")
    if not a.no_append:
        # the whole file is rewritten with the current header (older rows gain an empty
        # machine column), through a temporary file renamed: no partial history
        tmp = a.history + ".partial"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            w.writerows([{k: r.get(k, "") for k in FIELDS} for r in history] + rows)
        os.replace(tmp, a.history)
        print(f"appended {len(rows)} rows to {a.history}")
    if a.check and slow:
        print(f"slower than {a.limit}x the run's common factor:\n  " + "\n  ".join(slow))
        sys.exit(1)


if __name__ == "__main__":
    main()
