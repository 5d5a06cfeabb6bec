#!/usr/bin/env python3
"""Tests of benches/track.py on synthetic criterion output and history (stdlib only):
a kernel that alone runs 3x slower fails the check, a uniform 1.5x drift of every figure (the
reference's own run-to-run motion) passes, a class with no record is printed and not checked,
and a run without the reference kernel is refused.

    python3 benches/test_track.py
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import track  # noqa: E402

BENCHES = ["track/care_sign_100", "track/lyapunov_200", "track/fe_modes_1026", "track/scc_1e5"]


def write_run(root, baseline, times_ns):
    """criterion's layout: <root>/<group>/<bench>/<baseline>/{estimates,sample}.json."""
    for bench, t in times_ns.items():
        d = os.path.join(root, *bench.split("/"), baseline)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "estimates.json"), "w") as f:
            json.dump({"median": {"point_estimate": t * 1.05}}, f)
        with open(os.path.join(d, "sample.json"), "w") as f:
            json.dump({"iters": [1.0, 2.0, 3.0], "times": [t * 1.1, 2 * t, 3 * t * 1.2]}, f)


def write_history(path, cls, times_ns):
    ref = times_ns[track.REFERENCE]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=track.FIELDS)
        w.writeheader()
        for bench, t in times_ns.items():
            w.writerow({"commit": "c0", "date": "2026-01-01 00:00", "mode": "quick", "bench": bench,
                        "median_ns": t, "fastest_ns": t, "normalised": t / ref, "machine": cls})


class TrackCheck(unittest.TestCase):
    def run_track(self, recorded_class, now):
        base = {track.REFERENCE: 500e3, **{b: (i + 1) * 3e6 for i, b in enumerate(BENCHES)}}
        with tempfile.TemporaryDirectory() as d:
            crit = os.path.join(d, "criterion")
            write_run(crit, "now", {b: base[b] * now.get(b, 1.0) for b in base})
            hist = os.path.join(d, "history.csv")
            write_history(hist, recorded_class, base)
            before = open(hist).read()
            p = subprocess.run([sys.executable, os.path.join(HERE, "track.py"), "--criterion", crit,
                                "--baseline", "now", "--history", hist, "--check", "--no-append"],
                               capture_output=True, text=True, cwd=d)
            self.assertEqual(open(hist).read(), before, "--no-append rewrote the history")
            return p

    def test_a_kernel_three_times_slower_alone_fails(self):
        p = self.run_track(track.machine(), {"track/lyapunov_200": 3.0})
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("track/lyapunov_200", p.stdout)
        self.assertNotIn("track/care_sign_100:", p.stdout)

    def test_a_uniform_drift_passes(self):
        # every kernel 1.5x slower against the reference: the machine, not the code
        p = self.run_track(track.machine(), {b: 1.5 for b in BENCHES})
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("common factor of this run (median change): 1.50x", p.stdout)

    def test_a_slowdown_under_the_limit_passes(self):
        p = self.run_track(track.machine(), {"track/scc_1e5": 1.8})
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)

    def test_another_machine_class_is_not_checked(self):
        p = self.run_track("some other CPU (avx2)", {"track/lyapunov_200": 3.0})
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("no figures recorded on this machine class yet", p.stdout)

    def test_a_run_without_the_reference_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            crit = os.path.join(d, "criterion")
            write_run(crit, "now", {b: 1e6 for b in BENCHES})
            p = subprocess.run([sys.executable, os.path.join(HERE, "track.py"), "--criterion", crit,
                                "--baseline", "now", "--history", os.path.join(d, "h.csv"), "--check"],
                               capture_output=True, text=True, cwd=d)
            self.assertNotEqual(p.returncode, 0)
            self.assertIn(track.REFERENCE, p.stderr)


if __name__ == "__main__":
    unittest.main()
