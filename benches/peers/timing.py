"""The timing loop the matrix-equation peer scripts share (stdlib and NumPy only)."""
import time

import numpy as np


def median_time(f, min_time):
    """(f's last result, the median of its run times in ms), f run until min_time seconds have
    passed and at least 3 times."""
    ts = []
    t_end = time.perf_counter() + min_time
    while True:
        t0 = time.perf_counter(); out = f(); ts.append(time.perf_counter() - t0)
        if time.perf_counter() > t_end and len(ts) >= 3:
            return out, 1e3 * float(np.median(ts))
