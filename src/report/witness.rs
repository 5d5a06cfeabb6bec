//! The witnesses of the `differs, explained` rows: independent computations of what the
//! explanation in a golden row's note says the value is.
//!
//! Each witness is written from the definition, not through the kernel that produced the
//! reproduced value: its own free-free mode shapes (the exponentially stable form, roots by
//! Newton), its own quadrature (composite Gauss–Legendre), its own search over the incidence,
//! its own reachability (Warshall's closure), its own solution of the forced oscillator
//! (undetermined coefficients). A row is `differs, explained` only when the reproduced value
//! equals its witness and the published value does not (`report::compare`).

use crate::model::{Dof, GridDof};

/// The larger eigenvalue of the symmetric 2 × 2 matrix [[a, b], [b, d]] in closed form.
pub(crate) fn sym2x2_largest_eigenvalue(a: f64, b: f64, d: f64) -> f64 {
    let m = 0.5 * (a + d);
    let h = 0.5 * (a - d);
    m + (h * h + b * b).sqrt()
}

/// `x` printed to `digits` significant digits with its last two digits exchanged (2.32e-4 →
/// 2.23e-4): the reading "the digits were transposed".
pub(crate) fn transposed_last_two_digits(x: f64, digits: usize) -> f64 {
    let s = format!("{:.*e}", digits.saturating_sub(1), x);
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let mut chars: Vec<char> = mantissa.chars().collect();
    let idx: Vec<usize> = (0..chars.len())
        .filter(|&i| chars[i].is_ascii_digit())
        .collect();
    if idx.len() >= 2 {
        let (i, j) = (idx[idx.len() - 2], idx[idx.len() - 1]);
        chars.swap(i, j);
    }
    let m: String = chars.into_iter().collect();
    format!("{m}e{exp}").parse().unwrap_or(f64::NAN)
}

/// A free-free beam mode at unit tip deflection, ψ = φ/2 with
/// φ(ξ) = cosh xξ + cos xξ − σ(sinh xξ + sin xξ), σ = (cosh x − cos x)/(sinh x − sin x),
/// evaluated in the form ((1 − σ)e^{xξ} + (1 + σ)e^{−xξ})/2 + cos xξ − σ sin xξ, where 1 − σ is
/// formed without cancellation — no term exceeds a few units, so the shape is accurate to a few
/// ε for any mode.
pub(crate) struct FreeFreeShape {
    x: f64,
    sigma: f64,
    one_minus_sigma: f64,
}

impl FreeFreeShape {
    /// Mode `n` (1-based elastic mode): root of cos x − 1/cosh x = 0 near (n + ½)π by Newton.
    pub(crate) fn elastic(n: usize) -> FreeFreeShape {
        let mut x = (n as f64 + 0.5) * std::f64::consts::PI;
        for _ in 0..60 {
            let f = x.cos() - 1.0 / x.cosh();
            let df = -x.sin() + x.tanh() / x.cosh();
            let step = f / df;
            x -= step;
            if step.abs() <= 1e-16 * x {
                break;
            }
        }
        let den = x.sinh() - x.sin();
        let one_minus_sigma = (x.cos() - x.sin() - (-x).exp()) / den;
        FreeFreeShape {
            x,
            sigma: 1.0 - one_minus_sigma,
            one_minus_sigma,
        }
    }

    /// ψ(ξ) and dψ/dξ.
    pub(crate) fn eval(&self, xi: f64) -> (f64, f64) {
        let (x, s, oms) = (self.x, self.sigma, self.one_minus_sigma);
        let u = x * xi;
        let (ep, em) = ((u - x).exp(), (-u).exp());
        // (1 − σ)e^u = ((1 − σ)e^x) e^{u − x}
        let a = oms * x.exp();
        let phi = 0.5 * (a * ep + (1.0 + s) * em) + u.cos() - s * u.sin();
        let dphi = x * (0.5 * (a * ep - (1.0 + s) * em) - u.sin() - s * u.cos());
        (0.5 * phi, 0.5 * dphi)
    }

    /// ∫₀¹ ψ dξ from the antiderivative, each term of order one.
    pub(crate) fn integral(&self) -> f64 {
        let (x, s, oms) = (self.x, self.sigma, self.one_minus_sigma);
        let a = oms * x.exp();
        let hyper = 0.5 * (a * (1.0 - (-x).exp()) + (1.0 + s) * (1.0 - (-x).exp()));
        0.5 * (hyper + x.sin() + s * (x.cos() - 1.0)) / x
    }
}

/// Composite 5-point Gauss–Legendre over [0, 1] with `panels` equal panels.
fn gauss_legendre(panels: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    const NODES: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683_1,
        0.0,
        0.538_469_310_105_683_1,
        0.906_179_845_938_664,
    ];
    const WEIGHTS: [f64; 5] = [
        0.236_926_885_056_189_1,
        0.478_628_670_499_366_5,
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
    ];
    let h = 1.0 / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let mid = (k as f64 + 0.5) * h;
        for (t, w) in NODES.iter().zip(WEIGHTS) {
            sum += w * f(mid + 0.5 * h * t);
        }
    }
    0.5 * h * sum
}

/// Which solar moment.
#[derive(Clone, Copy)]
pub(crate) enum Surface {
    Absorbing,
    Reflecting,
}

/// The solar moment per unit width about the centre of a beam of length `l` deflected by
/// `delta0` in elastic mode `n`, at incidence `theta`, from its definition (eqs 4.5–4.6 per
/// unit width): absorbing `h₀l² ∫ g (a₀ŵ − c₀(ξ − ½)) dξ`, reflecting
/// `−2h₀l² ∫ g²/(1 + w′²)(w′ŵ + ξ − ½) dξ`, g = c₀ − a₀w′, over a beam that must be fully lit
/// (`None` when some quadrature node is in shadow).
fn moment(
    shape: &FreeFreeShape,
    l: f64,
    delta0: f64,
    h0: f64,
    theta: f64,
    s: Surface,
) -> Option<f64> {
    let (a0, c0) = theta.sin_cos();
    let mut lit = true;
    let v = gauss_legendre(400, |xi| {
        let (psi, dpsi) = shape.eval(xi);
        let (w, wp) = (delta0 * psi / l, delta0 * dpsi / l);
        let g = c0 - a0 * wp;
        lit &= g > 0.0;
        match s {
            Surface::Absorbing => g * (a0 * w - c0 * (xi - 0.5)),
            Surface::Reflecting => -2.0 * g * g / (1.0 + wp * wp) * (wp * w + xi - 0.5),
        }
    });
    lit.then_some(h0 * l * l * v)
}

/// The largest |moment| over incidences in (0, π/2) by golden-section search on the fully lit
/// range: (peak, incidence).
pub(crate) fn moment_peak(
    n: usize,
    l: f64,
    delta0: f64,
    h0: f64,
    s: Surface,
) -> Result<(f64, f64), String> {
    let shape = FreeFreeShape::elastic(n);
    let f = |t: f64| -> Result<f64, String> {
        moment(&shape, l, delta0, h0, t, s)
            .map(f64::abs)
            .ok_or_else(|| format!("beam not fully lit at incidence {t} rad"))
    };
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (0.2, 1.3);
    let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
    let (mut f1, mut f2) = (f(x1)?, f(x2)?);
    while hi - lo > 1e-9 {
        if f1 > f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - r * (hi - lo);
            f1 = f(x1)?;
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + r * (hi - lo);
            f2 = f(x2)?;
        }
    }
    let t = 0.5 * (lo + hi);
    Ok((f(t)?, t))
}

/// Eq 4.22 for elastic mode `n`: h₀ c₀²(1 + εᵣ) l δ₀ ∫₀¹ ψₙ dξ, with the integral from the
/// antiderivative.
pub(crate) fn eq422(n: usize, l: f64, delta0: f64, theta: f64, eps_r: f64, h0: f64) -> f64 {
    let c0 = theta.cos();
    h0 * c0 * c0 * (1.0 + eps_r) * l * delta0 * FreeFreeShape::elastic(n).integral()
}

/// θ″ + 3θ = Σ Fₖ sin(qₖτ), θ(0) = θ′(0) = 0, by undetermined coefficients: the coefficients of
/// sin(√3 τ) and of each sin(qₖτ) (aₖ = Fₖ/(3 − qₖ²); b = −Σ aₖqₖ/√3). No cos(√3τ) term.
pub(crate) fn forced_oscillator(forcing: &[(f64, f64)]) -> (f64, Vec<f64>) {
    let a: Vec<f64> = forcing.iter().map(|&(f, q)| f / (3.0 - q * q)).collect();
    let b = -forcing
        .iter()
        .zip(&a)
        .map(|(&(_, q), ak)| ak * q)
        .sum::<f64>()
        / 3f64.sqrt();
    (b, a)
}

/// The states unreachable from the inputs (0-based) of ẋ = A x + B u given as edge lists
/// (`a_edges`: (i, j) for a_ij ≠ 0, an edge j → i; `b_edges`: (i, k) for b_ik ≠ 0), by
/// Warshall's transitive closure of the n + m node digraph.
pub(crate) fn unreachable_by_closure(
    n: usize,
    m: usize,
    a_edges: &[(usize, usize)],
    b_edges: &[(usize, usize)],
) -> Vec<usize> {
    let size = n + m;
    let mut r = vec![vec![false; size]; size];
    for &(i, j) in a_edges {
        r[j][i] = true;
    }
    for &(i, k) in b_edges {
        r[n + k][i] = true;
    }
    for k in 0..size {
        let via = r[k].clone();
        for row in r.iter_mut() {
            if row[k] {
                for (x, &y) in row.iter_mut().zip(&via) {
                    *x |= y;
                }
            }
        }
    }
    (0..n).filter(|&i| !(0..m).any(|k| r[n + k][i])).collect()
}

/// "No actuator of the set pushes along z": when none of the (grid, dof) inputs is a z force
/// (dof 3), the rigid z translation, whose mode shape has unit z displacement at every grid and
/// nothing else, receives zero modal force from every actuator of the set and cannot be
/// controlled — `Some("no")`; `None` when some actuator has a z component (no verdict).
pub(crate) fn z_translation_uncontrollable(set: &[GridDof]) -> Option<&'static str> {
    (!set.iter().any(|g| g.dof == Dof::T3)).then_some("no")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_are_free_free_modes() {
        for n in 1..=12 {
            let s = FreeFreeShape::elastic(n);
            assert!((s.x.cos() * s.x.cosh() - 1.0).abs() <= 1e-9 * s.x.cosh());
            let (p0, _) = s.eval(0.0);
            assert!((p0 - 1.0).abs() < 1e-12, "psi(0) = {p0}");
            // ∫ψ = 0 (orthogonal to the rigid translation), by quadrature and antiderivative
            let q = gauss_legendre(200, |x| s.eval(x).0);
            assert!(
                q.abs() < 1e-12 && s.integral().abs() < 1e-12,
                "{q} {}",
                s.integral()
            );
        }
    }

    #[test]
    fn readings_and_closed_forms() {
        assert_eq!(transposed_last_two_digits(2.32e-4, 3), 2.23e-4);
        assert_eq!(sym2x2_largest_eigenvalue(1.0, 1.0, 1.0), 2.0);
        // θ'' + 3θ = sin τ: a = 1/2, b = −1/(2√3)
        let (b, a) = forced_oscillator(&[(1.0, 1.0)]);
        assert!((a[0] - 0.5).abs() < 1e-15 && (b + 0.5 / 3f64.sqrt()).abs() < 1e-15);
        // a chain 0 → 1 driven at 0, state 2 isolated
        assert_eq!(unreachable_by_closure(3, 1, &[(1, 0)], &[(0, 0)]), vec![2]);
    }
}
