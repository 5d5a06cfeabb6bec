#!/usr/bin/env python3
"""Oracle values for the free-free uniform beam, in 120-digit arithmetic (mpmath).

Writes golden/data/beam_free_free_mp.csv: for modes n = 1..40 the root x_n of cos x cosh x = 1
(x_n = beta_n L), and for selected modes the shape phi_n(xi) = cosh(x xi) + cos(x xi)
- sigma (sinh(x xi) + sin(x xi)), sigma = (cosh x - cos x)/(sinh x - sin x) (unit modal mass:
int_0^1 phi^2 = 1, phi(0) = 2), with its first and second xi-derivatives, at fixed xi.
The textbook form is evaluated in 120 digits, where its cancellation (about e^x / 2) is harmless,
so these are independent of flexspace's scaled double-precision form.
Usage: benches/peers/.venv/bin/python golden/tools/beam_modes_mp.py > golden/data/beam_free_free_mp.csv
"""
import mpmath as mp

mp.mp.dps = 120  # the textbook form cancels e^x / 2: x = 127 at n = 40 needs 56 digits more


def root(n):
    f = lambda x: mp.cos(x) - 1 / mp.cosh(x)
    x0 = (2 * n + 1) * mp.pi / 2
    return mp.findroot(f, (x0 - mp.mpf("0.3"), x0 + mp.mpf("0.3")), solver="anderson")


def shape(x, xi):
    s = (mp.cosh(x) - mp.cos(x)) / (mp.sinh(x) - mp.sin(x))
    u = x * xi
    phi = mp.cosh(u) + mp.cos(u) - s * (mp.sinh(u) + mp.sin(u))
    d1 = x * (mp.sinh(u) - mp.sin(u) - s * (mp.cosh(u) + mp.cos(u)))
    d2 = x * x * (mp.cosh(u) - mp.cos(u) - s * (mp.sinh(u) - mp.sin(u)))
    return phi, d1, d2


print("# Provenance: golden/tools/beam_modes_mp.py (mpmath, 120 digits); free-free uniform beam,")
print("#   cos(x) cosh(x) = 1, x = beta L; phi normalised to unit modal mass (phi(0) = 2).")
print("# kind,n,xi,value  (kind: root | phi | dphi | ddphi; xi empty for roots)")
print("kind,n,xi,value")
for n in range(1, 41):
    print(f"root,{n},,{mp.nstr(root(n), 25)}")
for n in [1, 2, 3, 4, 5, 8, 12, 16, 20, 30, 40]:
    x = root(n)
    for xi in ["0", "0.1", "0.25", "0.37", "0.5", "0.63", "0.9", "1"]:
        phi, d1, d2 = shape(x, mp.mpf(xi))
        print(f"phi,{n},{xi},{mp.nstr(phi, 22)}")
        print(f"dphi,{n},{xi},{mp.nstr(d1, 22)}")
        print(f"ddphi,{n},{xi},{mp.nstr(d2, 22)}")
