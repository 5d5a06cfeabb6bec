//! Adaptive Gauss–Kronrod quadrature (G7–K15) for vector-valued integrands.
//!
//! Written by hand, once, for one reason: the solar-pressure kernels integrate three or more
//! components (two force components, a moment, modal forces) that share one expensive
//! evaluation of the beam's shape, and apply the rule to values computed once and reused across
//! all incidence angles of a curve ([`rule_on_samples`]). The crates looked at integrate a scalar (`quad_gk`,
//! which also pulls in rayon) or return a heap-allocated `ndarray::Array1` per evaluation
//! (`quad-rs`); either would triple the shape evaluations or allocate in the inner loop of a
//! kernel whose goal is 91 angles × 4 modes in under 1 ms.
//!
//! # Algorithm
//! The 15-point Kronrod extension of the 7-point Gauss rule (nodes and weights from QUADPACK,
//! Piessens et al. 1983, `dqk15`): K15 is exact for polynomials of degree 22, G7 for degree 13;
//! each interval's error estimate is QUADPACK's scaling of `|K15 − G7|` (see
//! [`rule_on_samples`]). Global adaptive bisection: the interval with the largest estimate (the
//! maximum over components) is halved until the summed estimates are within tolerance or the
//! interval budget is spent (then `converged = false` and the estimate says how far off it is).
//! Cost: 15 evaluations per interval; finding the worst interval is a linear scan, O(m²)
//! bookkeeping for m intervals (m ≤ a few hundred here).

// Component loops index several parallel arrays at once.
#![allow(clippy::needless_range_loop)]

/// Kronrod nodes on [−1, 1] (the non-negative half; `XGK[7] = 0`); odd indices are the Gauss nodes.
pub const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for [`XGK`].
pub const WGK: [f64; 8] = [
    0.022_935_322_010_529_225,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights for the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
pub const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// The 15 nodes of the rule on [a, b], in the order [`rule_on_samples`] expects:
/// index 0 the centre, then pairs `c − h·XGK[j], c + h·XGK[j]` for j = 0..7.
pub fn nodes(a: f64, b: f64) -> [f64; 15] {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut x = [c; 15];
    for j in 0..7 {
        x[1 + 2 * j] = c - h * XGK[j];
        x[2 + 2 * j] = c + h * XGK[j];
    }
    x
}

/// K15 value and per-component error estimate from integrand values at [`nodes`]`(a, b)`;
/// `half_width = (b − a)/2`.
///
/// The estimate is QUADPACK's (`dqk15`): with `e = |K15 − G7|` and `r = ∫|f − K15/(b − a)|`
/// (by the Kronrod weights), `r · min(1, (200 e / r)^{3/2})` — for smooth integrands far
/// below `e` (which bounds the error of G7, not of K15) yet, in QUADPACK's long record, not
/// below the true error of K15; `e` itself where `r` is 0.
pub fn rule_on_samples<const K: usize>(
    f: &[[f64; K]; 15],
    half_width: f64,
) -> ([f64; K], [f64; K]) {
    let mut k = [0.0; K];
    let mut err = [0.0; K];
    let h = half_width.abs();
    for c in 0..K {
        let mut sk = WGK[7] * f[0][c];
        let mut sg = WG[3] * f[0][c];
        for j in 0..7 {
            let pair = f[1 + 2 * j][c] + f[2 + 2 * j][c];
            sk += WGK[j] * pair;
            if j % 2 == 1 {
                sg += WG[j / 2] * pair;
            }
        }
        let mean = 0.5 * sk;
        let mut asc = WGK[7] * (f[0][c] - mean).abs();
        for j in 0..7 {
            asc += WGK[j] * ((f[1 + 2 * j][c] - mean).abs() + (f[2 + 2 * j][c] - mean).abs());
        }
        k[c] = sk * half_width;
        let e = ((sk - sg) * h).abs();
        let r = asc * h;
        err[c] = if r > 0.0 && e > 0.0 {
            r * (200.0 * e / r).powf(1.5).min(1.0)
        } else {
            e
        };
    }
    (k, err)
}

/// The result of [`integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadrature<const K: usize> {
    /// The integral, per component.
    pub value: [f64; K],
    /// Estimated absolute error, per component (sum over intervals of [`rule_on_samples`]'s
    /// estimate).
    pub error: [f64; K],
    /// Integrand evaluations.
    pub evaluations: usize,
    /// Intervals in the final partition.
    pub intervals: usize,
    /// Whether `max(error) ≤ abs_tol` was reached within the interval budget.
    pub converged: bool,
}

/// A non-finite integrand value: where it happened.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the integrand is not finite at x = {x} (component {component})")]
pub struct NonFinite {
    /// The abscissa.
    pub x: f64,
    /// The component.
    pub component: usize,
}

/// ∫ₐᵇ f, adaptively, to absolute tolerance `abs_tol` on every component, with at most
/// `max_intervals` intervals.
///
/// # Errors
/// [`NonFinite`] when the integrand returns NaN or ±∞ (the interval is not bisected around it:
/// the caller's integrand is wrong).
pub fn integrate<const K: usize, F: FnMut(f64) -> [f64; K]>(
    mut f: F,
    a: f64,
    b: f64,
    abs_tol: f64,
    max_intervals: usize,
) -> Result<Quadrature<K>, NonFinite> {
    let mut evals = 0usize;
    let mut eval = |x: f64, evals: &mut usize| -> Result<[f64; K], NonFinite> {
        *evals += 1;
        let v = f(x);
        match v.iter().position(|t| !t.is_finite()) {
            Some(component) => Err(NonFinite { x, component }),
            None => Ok(v),
        }
    };
    let mut rule = |a: f64, b: f64, evals: &mut usize| -> Result<Interval<K>, NonFinite> {
        let x = nodes(a, b);
        let mut v = [[0.0; K]; 15];
        for (vi, &xi) in v.iter_mut().zip(x.iter()) {
            *vi = eval(xi, evals)?;
        }
        let (value, error) = rule_on_samples(&v, 0.5 * (b - a));
        Ok(Interval { a, b, value, error })
    };
    let mut parts = vec![rule(a, b, &mut evals)?];
    let total_err = |parts: &[Interval<K>]| {
        let mut e = [0.0; K];
        for p in parts {
            for c in 0..K {
                e[c] += p.error[c];
            }
        }
        e
    };
    loop {
        let err = total_err(&parts);
        let worst = err.iter().cloned().fold(0.0, f64::max);
        if worst <= abs_tol || parts.len() >= max_intervals.max(1) {
            let mut value = [0.0; K];
            for p in &parts {
                for c in 0..K {
                    value[c] += p.value[c];
                }
            }
            return Ok(Quadrature {
                value,
                error: err,
                evaluations: evals,
                intervals: parts.len(),
                converged: worst <= abs_tol,
            });
        }
        // bisect the interval with the largest estimate (max over components)
        let (i, _) = parts
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.error.iter().cloned().fold(0.0, f64::max)))
            .fold((0, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        let p = parts.swap_remove(i);
        let m = 0.5 * (p.a + p.b);
        if m <= p.a || m >= p.b {
            // cannot split further in floating point: keep it and stop refining it
            parts.push(Interval {
                error: [0.0; K],
                ..p
            });
            continue;
        }
        parts.push(rule(p.a, m, &mut evals)?);
        parts.push(rule(m, p.b, &mut evals)?);
    }
}

#[derive(Clone, Copy, Debug)]
struct Interval<const K: usize> {
    a: f64,
    b: f64,
    value: [f64; K],
    error: [f64; K],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_of_degree_22_are_exact() {
        // ∫₀¹ x²² = 1/23 with one interval
        let q = integrate(|x| [x.powi(22), 1.0], 0.0, 1.0, 1.0, 1).unwrap();
        assert!((q.value[0] - 1.0 / 23.0).abs() < 1e-16, "{:?}", q);
        assert!((q.value[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn weights_sum_to_two() {
        let sk: f64 = WGK[7] + 2.0 * WGK[..7].iter().sum::<f64>();
        let sg: f64 = WG[3] + 2.0 * (WG[0] + WG[1] + WG[2]);
        assert!((sk - 2.0).abs() < 1e-15 && (sg - 2.0).abs() < 1e-15);
    }

    #[test]
    fn non_finite_is_an_error() {
        let e = integrate(|x| [1.0 / (x - 0.5)], 0.0, 1.0, 1e-10, 100);
        // 0.5 is the centre node of the first interval
        assert!(e.is_err());
    }
}
