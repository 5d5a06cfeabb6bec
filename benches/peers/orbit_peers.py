"""Eq 4.26 side by side: SciPy's solve_ivp (DOP853, rtol 1e-10, atol 1e-12) over 20 orbits,
theta'' + 3 theta = 0.18 cos(10 tau) sin(2 tau), theta(0) = theta'(0) = 0, against the closed
form (eq 4.27 as derived: -0.002392 sin(sqrt3 tau) - 0.000638 sin 12 tau + 0.001475 sin 8 tau).
Prints evaluations, steps, wall time (median of repeats) and the maximum error at the output
points, for outputs at every step (no t_eval) and on a grid of 2001 points. The flexspace side
is `cargo bench --bench orbit` and the `reproduce` row C4.eq426.*."""
import time, json
import numpy as np
from scipy.integrate import solve_ivp

def f(t, y):
    return [y[1], -3.0 * y[0] + 0.18 * np.cos(10 * t) * np.sin(2 * t)]

def exact(t):
    a12 = 0.09 / (3 - 144); a8 = -0.09 / (3 - 64)  # coefficients of sin 12t and sin 8t
    c = -(12 * a12 + 8 * a8) / np.sqrt(3)
    return c * np.sin(np.sqrt(3) * t) + a12 * np.sin(12 * t) + a8 * np.sin(8 * t)

T = 20 * 2 * np.pi
for label, t_eval in [("every step", None), ("2001 points", np.linspace(0, T, 2001))]:
    ts = []
    for _ in range(5):
        t0 = time.perf_counter()
        r = solve_ivp(f, (0, T), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12, t_eval=t_eval)
        ts.append(time.perf_counter() - t0)
    err = float(np.max(np.abs(r.y[0] - exact(r.t))))
    print(json.dumps({"outputs": label, "nfev": int(r.nfev), "steps": int(len(r.t) - 1) if t_eval is None else None,
                      "wall_ms": 1e3 * float(np.median(ts)), "max_error": err}))
