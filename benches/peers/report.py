"""Runs every peer script of benches/peers/ and writes BENCHMARKS.md (called by all.sh).

Each generated section holds the command that produced it and its output verbatim: sizes, times
(medians or best-of as each script states), ratios and the accuracy columns side by side. The
last section, STATIC below, is fixed text written after them unchanged: flexspace's criterion
figures, side-by-side runs recorded with the individual peer scripts, and the explanations.
Nothing in BENCHMARKS.md is edited by hand: rerun `benches/peers/all.sh` to refresh the
generated sections, edit STATIC here to change the rest.
"""
import argparse, datetime, json, os, platform, subprocess, sys, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))

# Written unchanged at the end of BENCHMARKS.md by every run.
STATIC = """## flexspace alone, and recorded side-by-side runs

The sections above are rewritten by every run of `benches/peers/all.sh`. This section is static
text kept in `benches/peers/report.py` (a regeneration writes it unchanged): the criterion
figures of flexspace's own benches, side-by-side runs recorded with the individual peer scripts,
and the explanations, each with the command that produces it. Measured on a 2-core VM, noisy:
repeat runs vary by ±20 %; ratios are from one side-by-side run.

```sh
benches/peers/all.sh [--quick]                # every peer comparison -> BENCHMARKS.md
cargo bench --bench structure                 # criterion; FLEXSPACE_BENCH_MAX_N=100000 to skip 10^6
cargo bench --bench linalg                    # characteristic polynomials, controllability
cargo bench --bench beam                      # free-free beam roots and shapes
cargo bench --bench solar                     # solar loads: 91-angle curves for 4 modes
benches/peers/run.sh --sizes 100000 1000000   # side by side with SciPy on identical inputs
benches/peers/.venv/bin/python benches/peers/whole_peers.py --flexspace FLEXSPACE --out DIR   # whole processes
benches/peers/run_control.sh                  # controllability beside NumPy and SLICOT
benches/peers/run_care.sh [--m-div 4] [--threads 2]   # CARE beside SciPy, SLICOT SB02MD and SB02OD
benches/peers/run_lyap.sh [--threads 2]       # Lyapunov beside SciPy and SLICOT SB03MD
benches/peers/run_sylvester.sh [--threads 2]  # Sylvester beside SciPy and SLICOT SB04MD
benches/peers/run_schur.sh [--threads 2]      # the real Schur form beside SciPy (LAPACK DGEES)
benches/peers/run_reduce.sh                   # balanced truncation beside SLICOT AB09AD and python-control
benches/peers/run_norm.sh                     # H-infinity norm beside AB13DD, frequency response beside python-control
benches/peers/.venv/bin/python benches/peers/carex_peers.py --flexspace FLEXSPACE --out DIR   # CAREX forward errors
benches/peers/run_dare.sh                     # DARE beside SciPy and SLICOT SB02OD, DAREX
benches/track.sh [--full] [--check]           # criterion baselines normalised by a reference matmul; benches/history.csv
benches/peers/run_place.sh [--complex]        # pole placement beside SciPy place_poles
cargo bench --bench orbit                     # ODE integrators on eqs 4.24/4.26
cargo bench --bench coupling                  # coupling coefficients H, L; punch files; cluster test
cargo bench --bench fe                        # frame assembly, lowest 34 modes (FLEXSPACE_BENCH_LARGE=1 adds 10^5 dof)
benches/peers/.venv/bin/python benches/peers/orbit_peers.py   # eq 4.26 with SciPy solve_ivp
```

`benches/peers/run.sh` makes its own virtual environment (NumPy, SciPy from PyPI), writes the same
seeded patterns as Matrix Market files, times SciPy's `structural_rank` and
`connected_components(connection='strong')` on the loaded matrix and flexspace's kernel timings
(`structure --json`, file reading excluded) on the same file, checks that the answers agree, and
prints the ratios.

### Structure

criterion medians, seeded random patterns with 5 nonzeros a row (`cargo bench --bench structure`):

| kernel | n = 10⁴ | n = 10⁵ | n = 10⁶ |
|---|---|---|---|
| SCC (core-first search, the default) | 0.42 ms | 3.8 ms | 53 ms |
| SCC, plain Pearce search (`SccMethod::Dfs`) | 0.48 ms | 6.4 ms | 209 ms |
| term rank (matching) | 0.47 ms | 6.2 ms | 308 ms |
| term rank, adversarial chain (one augmenting path of length n) | 0.17 ms | 1.7 ms | 47 ms |
| input reachability (3 inputs) | 0.18 ms | 4.7 ms | 169 ms |
| minimum dedicated inputs | 1.6 ms | 19 ms | 640 ms |

SCC on structured patterns, default against plain search: one cycle through all states (the
chain) 16.0 / 15.7 ms at 10⁶; a lower bidiagonal pattern (10⁶ singletons, no core to find)
10.0 / 9.7 ms; the 7-point Laplacian of a 100³ grid 20 / 56 ms.

The operation counts are linear in nnz; the plain searches' wall time grows faster from 10⁵ to
10⁶ because the working set (≈ 40 MB at 10⁶) leaves the cache: a dependent random load costs
about 160 ns here from 8 MB up (measured with a pointer chase), and a depth-first search pays
one or two of them for every vertex it enters. Two design choices keep that chain of misses out
of the two kernels:

* **SCC, core-first.** Sparse patterns with a few nonzeros a row have a giant strongly connected
  component. It is found first by streaming sweeps (forward–backward from a pivot, push and
  pull sweeps over the rows in index order with one mark bit a vertex in cache; see the doc
  comment of `structure::strongly_connected_components`), collapsed to one vertex, and Pearce's
  search runs on what is left (1 % of the vertices on the random pattern). Every sweep result is
  a subset of the pivot's component, so stopping early is safe; patterns without a large core
  fall back to the plain search after a few wasted sweeps (+3 % on the bidiagonal pattern).
* **Term rank, side choice.** The first Pothen–Fan phase runs from the side with more lines of
  at most one entry (the random pattern's structurally empty columns), and the driver stays on
  a side while its phases halve in cost: 3.3 · 10⁶ edge scans instead of 6.7 · 10⁶. A search
  that meets only a *blocked* search's targets has not found a closed region, and its row is not
  marked hopeless: that pruning rule gives wrong term ranks on 5 of 15 000 random patterns
  (n = 30 to 3000 with 1–4 entries a row, each also transposed, with the columns first; none
  seen with the rows first), and a regression test keeps such a pattern.

Side by side with SciPy 1.17.1 on the same Matrix Market files (`benches/peers/run.sh`, best of
5, kernel time only; the term ranks agree and the SCC partitions agree block by block). One full
run, then the 10⁶ rows of two more runs:

| case | kernel | SciPy | flexspace | ratio |
|---|---|---|---|---|
| random n = 10⁴ | term rank (`structural_rank`) | 4.15 ms | 0.46 ms | 9.1× |
| random n = 10⁴ | SCC (`connected_components(strong)`) | 0.55 ms | 0.44 ms | 1.2× |
| random n = 10⁵ | term rank | 74.9 ms | 6.43 ms | 11.6× |
| random n = 10⁵ | SCC | 8.66 ms | 3.81 ms | 2.3× |
| random n = 10⁶ | term rank | 3298 ms | 252 ms | 13.1× (other runs: 13.2×, 13.4×) |
| random n = 10⁶ | SCC | 332 ms | 47.1 ms | 7.0× (other runs: 7.3×, 8.6×) |
| chain n = 10⁶ | term rank | 36.9 ms | 18.7 ms | 2.0× |
| chain n = 10⁶ | SCC | 13.4 ms | 15.9 ms | 0.8× (other runs: 0.9×, 0.9×) |

At n = 10⁶ the term rank is more than 10× and the SCC more than 2× as fast as SciPy's in all
three runs. On the chain (one cycle, where every search streams through memory in order)
SciPy's Pearce search is 15 % faster: ours also builds the block-triangular order and the member
lists, which SciPy's labels do not.

### Eigenvalues by blocks and characteristic polynomials

Eigenvalues by blocks, reducible n = 2000 with 40 blocks of 50 (`cargo bench --bench linalg`,
`eig_blocks`): 22.5 ms against 2.77 s for faer's dense eigenvalues of the whole matrix — **123×
faster** — and more accurate: the backward error on the diagonal blocks, σ_min(A_kk − λI)/‖A‖,
is 4.3 · 10⁻¹⁶ for the block eigenvalues and 1.2 · 10⁻⁸ for faer's whole-matrix eigenvalues
(they differ from each other by up to 7.3 · 10⁻⁸ ‖A‖).

Characteristic polynomials (`cargo bench --bench linalg`, criterion medians, random dense
matrices):

| n | 10 | 25 | 50 | 100 | 200 |
|---|---|---|---|---|---|
| Hessenberg route (O(n³)) | 4.3 µs | 24 µs | 116 µs | 0.37 ms | 2.2 ms |
| eigenvalue route | 17 µs | 117 µs | 0.51 ms | 2.5 ms | 13.5 ms |
| Leverrier (O(n⁴)) | 5.9 µs | 68 µs | 0.59 ms | 10.7 ms | 117 ms |

Leverrier is also the inaccurate one: largest relative coefficient error on `Q·diag(1..n)·Qᵀ` is
3.8 · 10⁻¹⁴ at n = 10, 1.3 · 10⁻⁹ at n = 20 and 4.9 · 10⁻³ at n = 30, against ≤ 7 · 10⁻¹⁵ for the
Hessenberg route; on Table I's K (n = 16) its three lowest coefficients (exactly 0) come out as
−4.6 · 10²⁷, −7.0 · 10³⁰ and −1.1 · 10³⁴.

### Numerical controllability

Side by side with NumPy (python-control's `ctrb` + `matrix_rank`) and SLICOT's AB01ND (slycot
0.7.1, default tolerance, `jobz='I'`) on the same seeded Matrix Market pairs
(`benches/peers/run_control.sh`; each time the best of runs totalling ≥ 0.2 s; flexspace's is its
bare staircase with T, `timings_ms.staircase` with `--time-staircase`). Single input;
`random`/`timing`: standard normal A and b (controllable); `hidden`: n₁ controllable + n₂
uncontrollable states coupled into the rest, hidden by a random orthogonal similarity. Bold =
wrong. Two runs agreed to ±5 % except where shown.

| case | n | true dim | NumPy Kalman rank | AB01ND | flexspace | NumPy ms | AB01ND ms | flexspace ms |
|---|---|---|---|---|---|---|---|---|
| random | 10 | 10 | 10 | 10 | 10 | 0.030 | 0.008 | 0.003 |
| random | 20 | 20 | **16** | 20 | 20 | 0.050 | 0.017 | 0.009 |
| random | 40 | 40 | **13** | 40 | 40 | 0.12 | 0.049 | 0.037 |
| random | 80 | 80 | **11** | 80 | 80 | 0.32 | 0.22 | 0.22 |
| hidden 30 + 10 | 40 | 30 | **13** | 30 | 30 | 0.12 | 0.044 | 0.052 |
| hidden 35 + 5 | 40 | 35 | **14** | 35 | 35 | 0.12 | 0.046 | 0.040 |
| hidden 20 + 20 | 40 | 20 | **14** | **40** | 20 | 0.11 | 0.048 | 0.037 |
| hidden 60 + 20 | 80 | 60 | **11** | **80** | 60 | 0.32 | 0.22 | 0.22 |
| timing | 50 | 50 | **14** | 50 | 50 | 0.17 | 0.075 | 0.062 |
| timing | 100 | 100 | **12** | 100 | 100 | 0.57 | 0.52 | 0.39 |
| timing | 200 | 200 | **7** | 200 | 200 | 2.5–3.2 | 5.7–6.5 | 2.5 |
| timing | 400 | 400 | fails (`ctrb` overflows) | 400 | 400 | — | 42–48 | 19 |

The staircase is as fast as SLICOT's at n = 80 and faster elsewhere (2.2–2.5× at n = 200 and
400), except when it stops early on an uncontrollable part: it then also computes that part's
eigenvalues (AB01ND does not), 1.2× slower at 30 + 10. AB01ND's default tolerance misses the
hidden blocks of 20 + 20 (coupling left 3.9 · 10⁻¹⁰ by rounding, its tolerance 1.2 · 10⁻¹¹) and
60 + 20 (4.0 · 10⁻⁸); flexspace flags those decisions close and its PBH arbiter confirms them
(refined margins ≤ 10⁻¹⁵). NumPy's Kalman rank depends on the scaling of A: on unscaled
standard-normal A, as here, it is wrong from n = 20.

criterion medians (`cargo bench --bench linalg -- controllability`, same timing family):

| n | 50 | 100 | 200 | 400 |
|---|---|---|---|---|
| staircase (bare, with T), 1 input | 0.066 ms | 0.42 ms | 2.7 ms | 23 ms |
| staircase, 5 inputs | 0.13 ms | 0.57 ms | 3.4 ms | 23 ms |
| full verdict (+ arbiter + modal check) | 1.2 ms | 4.0 ms | 22 ms | 106 ms |
| Kalman rank | 0.28 ms | 0.76 ms | 3.7 ms | 22 ms |
| PBH at every eigenvalue (O(n⁴)) | 16 ms | 119 ms | 1.25 s | — |

The full verdict costs 4–8× the bare staircase: its modal check needs the eigenvectors of the
controllable part. That check is what catches the pairs on which every staircase, SLICOT's
included, is blind: a 150-state pair with a hidden 50-state block left the coupling 0.52 at
step 100 (no small number anywhere in the staircase) while each hidden mode's PBH margin was
below 4 · 10⁻¹⁵ (`proptests/control.rs`, `hidden_blocks_of_order_40_and_80`).

Sylvester with a mixed spectrum (`cargo bench --bench linalg -- matrix_equations`, the
`sylvester` rows: Hessenberg–Schur to order 300, Bartels–Stewart on two Schur forms beyond) and
the real Schur form alone (`real_schur` rows), criterion medians in `target/criterion`; the
side-by-side figures are in the generated Sylvester section. The sign routes of both solvers (`sylvester_sign` and
`lyapunov` rows from n = 64) are in the generated Lyapunov and Sylvester sections.

### CARE

The generated sections above hold the side-by-side runs (m = n/10 and n/4, one and two threads)
and the CAREX forward errors. criterion (`cargo bench --bench linalg -- care`): sign 0.17 / 2.1 /
11 / 67 ms at n = 10 / 50 / 100 / 200 in an earlier run. `control::care` examines
stabilizability, detectability and the Hamiltonian's spectrum only on failure (a verified
stabilizing solution proves them): measured with the O(n⁴) stabilizability pre-check up front,
the n = 200 solve took 1.45 s. What two threads gain is in the two-thread section beside the
one-thread sections of the same run (the sign iteration's Bunch–Kaufman factorization and
triangular kernels on the 2n × 2n W scale less than its products and the Lyapunov solves).

Laub's ordered Schur method (`flexspace care --method schur`) gives the same X and residuals as
the sign method on the peer inputs (X within 3·10⁻¹² relative, residuals 1.8–3.3·10⁻¹⁵ at
n = 100, 400, 800), but is slower: whole processes 0.06 / 1.0 / 7.0 s against the sign
method's 0.02 / 0.47 / 2.6 s in one run; the reordering by swaps of adjacent blocks (DTRSEN's)
is unblocked.

### Pole placement

`benches/peers/run_place.sh` (medians in ms of the solve alone; random A, m = max(n/10, 2);
poles = A's spectrum mirrored into the left half plane and shifted by 0.5; cond₂ of the
unit-column eigenvector matrix of A − BK and the pole errors measured in NumPy for both):
n = 10: flexspace 1.4, SciPy `place_poles` (YT) 19 — cond 210 vs 308; n = 20: 2.2 / 399 —
2.3 · 10⁵ vs 4.2 · 10⁵; n = 50: 8.1 / 1237 — 1.1 · 10⁵ vs 1.6 · 10⁵; n = 100 (SciPy once: YT
is O(n⁵)): 39 / 105 564 — 1.4 · 10⁵ vs 1.6 · 10⁵; flexspace alone: n = 200 560 ms, n = 400
2.4 s. Pole errors ≤ 4 · 10⁻¹⁰ relative for both. Lightly damped complex pairs (`--complex`,
−0.05k ± ik): n = 10: 0.62 / 12 ms, cond 220 vs SciPy 152; n = 20: 1.1 / 244, 4.4 · 10⁴ vs
2.6 · 10⁴; n = 50: 14 / 979, 9.9 · 10⁴ vs 1.6 · 10⁵ — SciPy's YT, which revisits every pair of
columns each sweep (O(n²) rank-2 updates), finds better-conditioned eigenvectors on the small
complex cases; flexspace's sweeps are O(n³) and it is 17–70× faster. KNV's §4 Example 1
(`proptests/place.rs`): cond 4.18 (SciPy KNV0 4.28, YT 4.51), complex poles 5.40 (YT 5.55),
2, 2, 3, 3: 28.0 (YT 28.0). criterion (`cargo bench --bench linalg -- place`): KNV 0.38 / 0.99 /
6.1 / 56 / 168 ms at n = 10 / 20 / 50 / 100 / 200; single input n = 10: KNV 0.13 ms, Ackermann
0.068 ms; modal decoupling n = 50, r = 10: 2.1 ms; spillover, 50 modes: 3.1 ms.

### Solar loads

`cargo bench --bench solar` (criterion medians): one 91-angle curve for the first four modes,
absorbing and reflecting loads together, 0.21 ms at tip deflection 0.01 l and 0.67 ms at 0.1 l
(shadow boundaries at grazing angles: a Newton solve and a fresh 15-point rule per partly lit
piece); preparing the four beams adds 0.1 ms; one load of mode 4 at 80°: 0.54 µs (fully lit) and
5.9 µs (shadowed).

### ODE integration and event location

Event location (`ode::integrate_events`, `proptests/orbit.rs`): zeros of an event function
located on the dense output by Illinois regula falsi to a few ulps of t — every zero of
sin(ωt + p) and of its derivative found in order within 10⁻⁹ of the exact times by both adaptive
methods, directions and terminal stops; the cost is 3 extra evaluations per step with a crossing
for DOP853 (its dense output) and none for Dopri5, checked by counting.

ODE integration (`cargo bench --bench orbit`, `benches/peers/orbit_peers.py`): eq 4.26 over 20
orbits, DOP853 with rtol 10⁻¹⁰, atol 10⁻¹²: flexspace 40 022 evaluations, 2910 steps (425
rejected), max error against the closed form 1.0 · 10⁻¹², 2.4 ms; SciPy `solve_ivp` 40 022
evaluations, 2910 steps, 1.0 · 10⁻¹², 202 ms — the same algorithm step for step, 84× less wall
time. On a 2001-point output grid: 46 022 vs 46 025 evaluations, error 2.3 · 10⁻¹² both, 3.0 vs
355 ms (118×). Dopri5 on the same problem: 82 214 evaluations, 4.4 ms; RK4 with h = 0.002:
251 329 evaluations, 11 ms; eq 4.24 (pitch and two modes) over 30 orbits: 8.5 ms; the dumbbell
model (eqs 4.28–4.30, 8 states) over 30 orbits: 11.6 ms, its large-amplitude form (Fig. 4.15)
11.3 ms.

### Coupling coefficients and modal files

`cargo bench --bench coupling`: 112 points × 34 modes: H 13 µs, L 86 µs (the report's
point-by-point loops for L: 3.0 ms, 34× slower); 10⁵ points × 100 modes: H 194 ms, L 794 ms.
NASTRAN punch files (`modal_files` group), 112 grids × 34 modes (1.2 MB): write 3.9 ms, read
2.3 ms; 10⁴ grids × 100 modes (150 MB): write 1.09 s, read 0.51 s (300 MiB/s). The
frequency-cluster controllability test against the staircase on the same reduced modal pair
(8 actuators, 6 rigid modes): 34 modes 44 µs vs 497 µs, 200 modes 0.28 vs 20 ms, 800 modes 0.72
vs 653 ms — O(m p) against O(m³).

### Finite elements and the Hoop/Column-like model

`cargo bench --bench fe` (free-free frame lattices, criterion medians): assembly of K and M
2.0 ms (1026 dof), 19 ms (10 050), 0.50 s (100 200); the lowest 34 modes 96 ms (1026; the dense
shift-invert oracle of all modes 607 ms). Beside SciPy's eigsh at 10 050 and 100 200 dof: the
generated FE section above.

The Hoop/Column-like model (`cargo bench --bench fe -- hoop_column`, criterion medians): build
and assemble 0.92 ms (954 dof), the 34 modes with their names 62 ms (954 active dof, above the
300 of the dense shift-invert: the block shift-invert method), the shipped closed-loop scenario
(LQR on 13 modes, 34-mode response over 120 s, 2401 outputs) 29 ms with the exact propagator
e^{A_cl Δt}; integrated instead by DOP853 at rtol 10⁻⁹ the same response took 298 ms (61 808
evaluations of the 68-state right-hand side).

### Free-free beam

`cargo bench --bench beam` (criterion medians): the first 1000 roots 1.39 ms (1.4 µs a root); a
1001-point curve of φ 53 µs (mode 1) … 59 µs (mode 100), 55 ns a point.

### Building with `rerun`

The rerun dependency tree is the heavy part of a build: about 3 minutes for
`cargo check --features rerun` and 20+ minutes for the first release build on 2 cores (the
figures `.ci/run` states; no build log is kept with them).
"""

# Written after the generated sections by every run.
TAIL = (
    "## Where a peer is faster, and why\n\n"
    "* **SCC on chains** (SciPy `connected_components`, one cycle through all states): both "
    "run a depth-first search that streams through memory in order; SciPy's Pearce search "
    "is about 15 % faster there, and flexspace also builds the block-triangular order and the "
    "member lists SciPy's labels do not. On the random patterns flexspace finds the giant "
    "component by streaming sweeps first (Structure, below), which SciPy does not.\n"
    "* **CARE at small orders** (SLICOT SB02MD, n = 10 in the CARE table): SB02MD takes a "
    "fraction of a millisecond; flexspace's solve there is mostly fixed costs (work arrays, "
    "the closed-loop eigenvalues and residual it returns) and, for n up to "
    "`DD_AUTO_MAX_ORDER` (32), Newton steps whose residual is formed in double-double "
    "arithmetic, which SB02MD does not do (the CAREX forward-error table shows what they buy; "
    "`flexspace care --residual working` leaves them out).\n"
    "* **FE modes, residuals** (SciPy eigsh): ARPACK's shift-invert Lanczos on SuperLU ends "
    "with residuals about ten times smaller than the block solver's; both are at 10^-14 or "
    "below (FE modes table).\n"
    "* **Controllability on the hidden-block cases** (SLICOT AB01ND): when the staircase stops "
    "on an uncontrollable part flexspace also computes that part's eigenvalues and confirms "
    "the close decision with its PBH arbiter; AB01ND does neither (and misses two of the "
    "hidden blocks at its default tolerance).\n"
)

# The peers' BLAS on one thread, as flexspace's dense kernels run (like for like).
ONE_THREAD = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


TWO_THREADS = {**os.environ, "OPENBLAS_NUM_THREADS": "2", "OMP_NUM_THREADS": "2", "MKL_NUM_THREADS": "2"}


def run(cmd, cwd=root, env=ONE_THREAD):
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    dt = time.perf_counter() - t
    out = r.stdout.strip()
    if r.returncode != 0:
        out += f"\n\n(exit code {r.returncode})\n{r.stderr.strip()[-2000:]}"
    return out, dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexspace", required=True)
    ap.add_argument("--python", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--markdown", required=True)
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    fx, py, q = a.flexspace, a.python, a.quick
    sections = [
        ("Structure: term rank and strongly connected components (SciPy csgraph)",
         "Seeded random patterns (5 nonzeros a row) and an adversarial chain; SciPy's `structural_rank` and `connected_components(connection='strong')` on the loaded matrix against `flexspace structure --json` kernel timings on the same file; best of 3; answers compared (term rank; for SCC the partition itself, block by block against SciPy's labels).",
         [py, f"{here}/peers.py", "--flexspace", fx, "--out", a.out, "--sizes"] + (["10000", "100000"] if q else ["10000", "100000", "1000000"])),
        ("Whole processes: `flexspace structure` against a SciPy script (time and peak memory)",
         "The user's wall clock: each side a process of its own on the same file under `/usr/bin/time` (wall clock, peak resident memory), at 1 and 2 threads; SciPy reads with `mmread` (fast_matrix_market), converts with `tocsr` and runs `structural_rank` and `connected_components`; flexspace reads with `--threads` and also computes the minimum dedicated inputs. Read: the reading alone as each process reports it (flexspace's includes building the row lists, SciPy's is the COO arrays). Best of 3.",
         [py, f"{here}/whole_peers.py", "--flexspace", fx, "--out", f"{a.out}/whole", "--sizes"] + (["100000"] if q else ["1000000"])),
        ("Eigenvalues by blocks and characteristic polynomials (NumPy)",
         "Reducible matrices with hidden 50 x 50 blocks of known eigenvalues (NumPy `eigvals` on the whole matrix against `flexspace eig`), and Q diag(1..n) Q^T against the exact integer coefficients (NumPy `poly` against `flexspace charpoly --method hessenberg`).",
         [py, f"{here}/linalg_peers.py", "--flexspace", fx, "--out", f"{a.out}/linalg"] + (["--eig-sizes", "500", "1000"] if q else [])),
        ("Numerical controllability (NumPy Kalman rank, SLICOT AB01ND via slycot)",
         "Seeded pairs (random, hidden uncontrollable blocks under a random orthogonal similarity, timing family); the controllable dimension each finds and its time (flexspace: its bare staircase).",
         [py, f"{here}/control_peers.py", "--flexspace", fx, "--out", f"{a.out}/control", "--json-out", f"{a.out}/control/results.json"] + (["--min-time", "0.05"] if q else [])),
        ("CARE (SciPy solve_continuous_are, SLICOT SB02MD and SB02OD via slycot), m = n/10",
         "Random A, m = max(n/10, 1), Q = R = I; medians of the solve alone; residuals by one NumPy definition. Newton–Kleinman from n = 200, SciPy and SB02OD above n = 400 left out (seconds to minutes a solve).",
         [py, f"{here}/care_peers.py", "--flexspace", fx, "--out", f"{a.out}/care", "--newton-max-n", "100", "--sizes"] + (["10", "50", "100"] if q else ["10", "50", "100", "200", "400", "800"])),
        ("CARE, m = n/4",
         "As above with m = n/4.",
         [py, f"{here}/care_peers.py", "--flexspace", fx, "--out", f"{a.out}/care4", "--m-div", "4", "--newton-max-n", "100", "--sizes"] + (["100"] if q else ["100", "200", "400", "800"])),
        ("Lyapunov (SciPy solve_continuous_lyapunov, SLICOT SB03MD via slycot)",
         "Stable random A (spectrum about -1.5), Q = LL^T + I; medians of the solve alone; flexspace's automatic route and its Bartels-Stewart route; residuals by one NumPy definition.",
         [py, f"{here}/lyap_peers.py", "--flexspace", fx, "--out", f"{a.out}/lyap", "--sizes"] + (["100", "200"] if q else ["100", "200", "400", "800"])),
        ("Sylvester (SciPy solve_sylvester, SLICOT SB04MD via slycot)",
         "A X + X B = C with A, B of one order: both stable (spectra about -1.5, the sign route's case), then B with a mixed spectrum (flexspace's automatic route declines the sign route after at most two steps when the iterates' mean eigenvalue real part shows the mixed spectrum, then solves by Hessenberg-Schur to n = 300 and Bartels-Stewart beyond); medians of the solve alone; residuals by one NumPy definition.",
         [py, f"{here}/sylvester_peers.py", "--flexspace", fx, "--out", f"{a.out}/sylvester", "--sizes"] + (["100", "200"] if q else ["100", "200", "400", "800"])),
        ("Real Schur form (SciPy schur, LAPACK DGEES)",
         "Gaussian A; `flexspace schur` (its time includes the two products that check U and T) beside `scipy.linalg.schur`; medians of the decomposition alone; backward errors and orthogonality by one NumPy definition.",
         [py, f"{here}/schur_peers.py", "--flexspace", fx, "--out", f"{a.out}/schur", "--sizes"] + (["100", "200"] if q else ["100", "200", "400", "800"])),
        ("Balanced truncation (SLICOT AB09AD via slycot, python-control balanced_reduction)",
         "Stable random A (spectrum about -1.5), m = p = 2, reduced to order min(n/10, 10); medians of the reduction alone; the Hankel singular values against AB09AD's (Hammarling's factored Lyapunov solver); each reduced model's largest error over a 61-point frequency sweep (NumPy) beside the bound 2 sum_{i>r} sigma_i.",
         [py, f"{here}/reduce_peers.py", "--flexspace", fx, "--out", f"{a.out}/reduce", "--sizes"] + (["50", "100"] if q else ["50", "100", "200", "400"])),
        ("System norms and frequency response (SLICOT AB13DD via slycot, python-control frequency_response / TB05AD)",
         "m = p = 2: a stable random A (spectrum about -1.5) and a lightly damped modal model (n/2 modes from 1 to 100 rad/s, damping 0.005, block-diagonal first-order form). H-infinity: `flexspace norm` (its `hinf` timing alone) beside AB13DD (tol 1e-10); the two values' difference and sigma_max(G(jw)) at each one's peak frequency by NumPy (a value of the function: the larger is the better peak). Frequency response: 200 log-spaced frequencies from 1e-2 to 1e3, `flexspace freqresp` (its solve timing, which includes the singular values of every point) beside python-control's `frequency_response` and NumPy solves; the largest relative difference from NumPy's solves.",
         [py, f"{here}/norm_peers.py", "--flexspace", fx, "--out", f"{a.out}/norm", "--sizes"] + (["100", "200"] if q else ["100", "200", "400", "800"])),
        ("CAREX forward errors (SciPy, SLICOT SB02MD and SB02OD)",
         "The CAREX examples with a closed-form solution (Abels & Benner 1999, SLICOT BB01AD) over their parameter ranges; the reference X is the stabilizing solution of the data as written (every digit), computed in 60-digit arithmetic (mpmath) by Newton from the closed form.",
         [py, f"{here}/carex_peers.py", "--flexspace", fx, "--out", f"{a.out}/carex"]),
        ("Two threads: CARE (m = n/10) and Lyapunov",
         "The same problems with `flexspace --threads 2` and the peers' BLAS on two threads (`OPENBLAS_NUM_THREADS=2`); compare with the one-thread sections above.",
         [py, f"{here}/care_peers.py", "--flexspace", fx, "--out", f"{a.out}/care2", "--threads", "2", "--newton-max-n", "0", "--sizes"] + (["100"] if q else ["200", "400", "800"]),
         [py, f"{here}/lyap_peers.py", "--flexspace", fx, "--out", f"{a.out}/lyap2", "--threads", "2", "--sizes"] + (["200"] if q else ["400", "800"])),
        ("DARE (SciPy solve_discrete_are, SLICOT SB02OD via slycot) and the DAREX forward errors",
         "Random A (standard normal over sqrt(n)), m = n/10, Q = R = I; medians; flexspace's time is the whole `flexspace dare --json` process (start-up and file reading included), the peers' the call alone; residuals by one NumPy definition; then the DAREX examples with a closed-form X (Abels–Benner), forward errors.",
         [py, f"{here}/dare_peers.py", "--flexspace", fx, "--out", f"{a.out}/dare", "--sizes"] + (["50", "100"] if q else ["50", "100", "200", "400"])),
        ("FE modes (SciPy eigsh shift-invert, ARPACK + SuperLU)",
         "The lowest 34 modes of the free-free frame lattice mast (`examples/fe_export.rs`: 10 050 and 100 200 dof); `flexspace modes` with its automatic shift (two passes) and again at the shift it chose, eigsh at that same shift (it has no automatic one); solve times alone (best of 3, of 1 at 10^5 dof), frequencies, and the largest relative residual ||K phi - lam M phi|| / ((||K||_1 + |lam| ||M||_1) ||phi||) of each answer by one NumPy definition.",
         [py, f"{here}/fe_peers.py", "--flexspace", fx, "--out", f"{a.out}/fe", "--lattices"] + (["3x3x19"] if q else ["5x5x67", "10x10x167"])),
        ("Pole placement (SciPy place_poles)",
         "Random A, m = max(n/10, 2); poles = A's spectrum mirrored into the left half plane and shifted; medians; eigenvector conditioning and pole errors measured in NumPy for both.",
         [py, f"{here}/place_peers.py", "--flexspace", fx, "--out", f"{a.out}/place", "--sizes"] + (["10", "20"] if q else ["10", "20", "50"])),
        ("ODE: eq 4.26 over 20 orbits (SciPy solve_ivp DOP853, rtol 1e-10, atol 1e-12)",
         "SciPy first (evaluations, wall time, largest error against the closed form), then `flexspace simulate scenarios/eq4_26.toml --json` (the same problem, tolerances and 2001-point output grid).",
         [py, f"{here}/orbit_peers.py"]),
    ]
    parts = []
    for title, what, cmd, *more in sections:
        print(f"== {title}", file=sys.stderr)
        if title.startswith("Two threads"):
            outs = [run(c, env=TWO_THREADS) for c in [cmd] + more]
            out, dt = "\n\n".join(o for o, _ in outs), sum(d for _, d in outs)
        else:
            out, dt = run(cmd)
        if title.startswith("ODE"):
            r = subprocess.run([fx, "simulate", "scenarios/eq4_26.toml", "--json"], cwd=root, capture_output=True, text=True)
            if r.returncode == 0:
                j = json.loads(r.stdout)
                out += "\n" + json.dumps({"flexspace": "2001 points", "nfev": j["stats"]["rhs_evaluations"],
                                          "steps": j["stats"]["steps"], "wall_ms": j["wall_ms"],
                                          "max_pitch_deg": j["max_pitch_deg"]})
        def show(c):
            if c == fx:
                return "flexspace"
            if c == py:
                return "python"
            return os.path.relpath(c, root) if os.path.isabs(c) else c
        shown = "`; `".join(" ".join(show(c) for c in c2) for c2 in [cmd] + more)
        parts.append(f"## {title}\n\n{what}\n\n`{shown}` ({dt:.0f} s)\n\n```\n{out}\n```\n")
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "")
    except OSError:
        pass
    vers = subprocess.run([py, "-c", "import numpy, scipy; import importlib.metadata as m; print('numpy', numpy.__version__, 'scipy', scipy.__version__, 'control', m.version('control'), 'slycot', m.version('slycot'), 'mpmath', m.version('mpmath'))"], capture_output=True, text=True).stdout.strip()
    head = (f"# Benchmarks: flexspace beside its peers\n\nWritten by `benches/peers/all.sh{' --quick' if q else ''}` on "
            f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC; {platform.machine()}, {os.cpu_count()} cores, {cpu}; "
            f"{vers}; {subprocess.run([fx, '--version'], capture_output=True, text=True).stdout.strip()}.\n\n"
            "Every peer's BLAS runs on one thread (`OPENBLAS_NUM_THREADS=1`), as flexspace's dense "
            "kernels do by default, except in the two-thread section, where both sides run on two "
            "(`--threads 2`, `OPENBLAS_NUM_THREADS=2`), and the whole-process section, which says its own. "
            "Run with nothing else on the machine. These machines are noisy (repeat runs vary by about "
            "±20 %): compare the columns of one run, "
            "not runs with each other. The last section (flexspace alone, and recorded side-by-side "
            "runs) holds the criterion figures (`cargo bench`), runs recorded with the individual "
            "peer scripts and the explanations of where a peer is faster.\n\n")
    with open(a.markdown, "w", encoding="utf-8") as f:
        f.write(head + "\n".join(parts) + "\n" + TAIL + "\n" + STATIC)
    print(f"wrote {a.markdown}", file=sys.stderr)


if __name__ == "__main__":
    main()
