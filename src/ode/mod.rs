//! Explicit Runge–Kutta integration with error control and dense output: Dormand–Prince 5(4)
//! and 8(5,3) (Hairer's DOP853), and classic fixed-step RK4 as the reference.
//!
//! Hand-written rather than taken from a crate: `ode_solvers` (the most used, nalgebra-based)
//! offers DOP853 and Dopri5 but dense output only on a fixed output grid, no event location,
//! and pins its own nalgebra; `differential-equations` and `russell_ode` bring large trees.
//! The methods here follow Hairer–Nørsett–Wanner and SciPy's `solve_ivp` step by step (the
//! same error norms, step-size controller and initial step), so that evaluation counts can be
//! compared with SciPy's like for like.

#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Serialize;

mod tableaus;

use tableaus::*;

/// The right-hand side `y′ = f(t, y)`.
pub trait OdeSystem {
    /// Dimension of y.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dy`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]);
}

/// A closure as an [`OdeSystem`].
pub struct FnSystem<F: FnMut(f64, &[f64], &mut [f64])> {
    /// Dimension.
    pub dim: usize,
    /// f(t, y, dy).
    pub f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy)
    }
}

/// The integration method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OdeMethod {
    /// Dormand–Prince 5(4), 6 evaluations a step (FSAL), 4th-order dense output (no extra
    /// evaluations).
    Dopri5,
    /// Hairer's DOP853: order 8, error estimated by the 5th- and 3rd-order embedded formulas, 12
    /// evaluations a step, 7th-order dense output (3 extra evaluations in each step that holds an
    /// output point).
    #[default]
    Dop853,
    /// Classic 4th-order Runge–Kutta with a fixed step (the reference); 4 evaluations a step,
    /// cubic Hermite output between steps.
    Rk4,
}

/// Options of [`integrate`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct OdeOptions {
    /// The method (default DOP853).
    pub method: OdeMethod,
    /// Relative tolerance (default 1e-10).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-12).
    pub atol: f64,
    /// The step: required for RK4; for the adaptive methods, `Some(h)` fixes the step (no error
    /// control: for convergence studies), `None` lets the controller choose.
    pub step: Option<f64>,
    /// Largest step (default ∞).
    pub max_step: f64,
    /// Give up after this many steps (default 10⁷).
    pub max_steps: usize,
}

impl Default for OdeOptions {
    fn default() -> Self {
        OdeOptions {
            method: OdeMethod::Dop853,
            rtol: 1e-10,
            atol: 1e-12,
            step: None,
            max_step: f64::INFINITY,
            max_steps: 10_000_000,
        }
    }
}

impl OdeOptions {
    /// With another method.
    pub fn with_method(mut self, method: OdeMethod) -> Self {
        self.method = method;
        self
    }
    /// With these tolerances.
    pub fn tolerances(rtol: f64, atol: f64) -> Self {
        OdeOptions {
            rtol,
            atol,
            ..Default::default()
        }
    }
    /// With a fixed step.
    pub fn fixed_step(h: f64) -> Self {
        OdeOptions {
            step: Some(h),
            ..Default::default()
        }
    }
}

/// Errors of [`integrate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError {
    /// A bad option or interval.
    #[error("{what} = {value} is invalid: {why}")]
    BadParameter {
        /// Which.
        what: &'static str,
        /// Value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// y0 has the wrong length.
    #[error("initial state has {found} components, the system {expected}")]
    Dimension {
        /// The system's dimension.
        expected: usize,
        /// Given.
        found: usize,
    },
    /// An output time outside the interval or out of order.
    #[error("output time {index} (0-based) = {t} is outside [t0, t_end] or not increasing")]
    BadOutputTime {
        /// 0-based index.
        index: usize,
        /// The time.
        t: f64,
    },
    /// The solution or the right-hand side became NaN or infinite.
    #[error("the solution is not finite at t = {t} (component {index}, 0-based): the problem blew up or the right-hand side returned NaN")]
    NonFinite {
        /// Time.
        t: f64,
        /// Component.
        index: usize,
    },
    /// The controller needed a step below the floating-point resolution of t.
    #[error("step size {h:e} at t = {t} is below the resolution of t: the problem is too stiff or singular there for an explicit method")]
    StepTooSmall {
        /// Time.
        t: f64,
        /// Step.
        h: f64,
    },
    /// More steps than `max_steps`.
    #[error("{steps} steps taken by t = {t} without reaching the end")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// Steps.
        steps: usize,
    },
}

/// Counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Right-hand-side evaluations.
    pub rhs_evaluations: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
}

/// The states at the output times.
#[derive(Clone, Debug, Serialize)]
pub struct OdeOutcome {
    /// Dimension.
    pub dim: usize,
    /// Output times.
    pub t: Vec<f64>,
    /// States, row-major (`y[i * dim + k]` is component k at `t[i]`).
    pub y: Vec<f64>,
    /// Counters.
    pub stats: Stats,
}

impl OdeOutcome {
    /// The state at output i.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.y[i * self.dim..(i + 1) * self.dim]
    }
    /// Component k over all outputs.
    pub fn component(&self, k: usize) -> Vec<f64> {
        (0..self.t.len())
            .map(|i| self.y[i * self.dim + k])
            .collect()
    }
    /// max |component k| over all outputs.
    pub fn max_abs(&self, k: usize) -> f64 {
        (0..self.t.len()).fold(0.0, |m, i| m.max(self.y[i * self.dim + k].abs()))
    }
}

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// RMS norm.
fn rms(v: impl Iterator<Item = f64>, n: usize) -> f64 {
    (v.map(|x| x * x).sum::<f64>() / n.max(1) as f64).sqrt()
}

struct Counter<'a, S: OdeSystem> {
    sys: &'a mut S,
    n: usize,
}

impl<S: OdeSystem> Counter<'_, S> {
    fn f(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.n += 1;
        self.sys.rhs(t, y, dy);
    }
}

fn first_nonfinite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// Integrates `y′ = f(t, y)`, `y(t0) = y0` over `[t0, t_end]` (t_end > t0) and returns the
/// states at `t_eval` (increasing, inside the interval), or at every step end when `t_eval` is
/// empty (t0 included).
///
/// # Algorithm
/// Adaptive methods: SciPy's controller — error norm `‖err / (atol + rtol · max(|y|, |y_new|))‖`
/// (RMS; DOP853 combines its two estimators as Hairer does, `‖e₅‖² / √(‖e₅‖² + 0.01‖e₃‖²)`),
/// step factor `0.9 · err^(−1/(q+1))` clipped to [0.2, 10] (no growth right after a rejection),
/// q the estimator's order (4 and 7), and Hairer's initial-step heuristic (one extra
/// evaluation). Output points inside a step are interpolated by the method's dense output.
///
/// # Complexity
/// Per step: s evaluations and O(s · dim) work (s = 6, 12, 4).
///
/// # Errors
/// [`OdeError`]: a bad interval, tolerance, step or output time; a wrong dimension; a
/// non-finite state; a step below the resolution of t; more than `max_steps` steps.
///
/// # References
/// E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.
/// (Springer 1993), §II.4–II.6 and §II.10; SciPy `scipy.integrate.solve_ivp` (RK45, DOP853).
///
/// # Examples
/// ```
/// use flexspace::ode::{integrate, FnSystem, OdeOptions};
/// // y' = -y: y(1) = e^-1
/// let mut sys = FnSystem { dim: 1, f: |_t: f64, y: &[f64], dy: &mut [f64]| dy[0] = -y[0] };
/// let out = integrate(&mut sys, 0.0, &[1.0], 1.0, &[1.0], &OdeOptions::default()).unwrap();
/// assert!((out.y[0] - (-1.0f64).exp()).abs() < 1e-11);
/// ```
pub fn integrate<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    t_eval: &[f64],
    opts: &OdeOptions,
) -> Result<OdeOutcome, OdeError> {
    integrate_observed(sys, t0, y0, t_end, t_eval, opts, &mut |_| {})
}

/// [`integrate`], calling `observer(t)` after every accepted step (progress reporting).
///
/// # Errors
/// As [`integrate`].
#[allow(clippy::too_many_arguments)]
pub fn integrate_observed<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    t_eval: &[f64],
    opts: &OdeOptions,
    observer: &mut dyn FnMut(f64),
) -> Result<OdeOutcome, OdeError> {
    integrate_events(sys, t0, y0, t_end, t_eval, opts, &mut [], observer).map(|r| r.0)
}

/// An event function `g(t, y)` whose zeros [`integrate_events`] locates.
pub struct Event<'a> {
    /// g(t, y).
    pub g: &'a mut dyn FnMut(f64, &[f64]) -> f64,
    /// 0: any zero crossing; > 0: only where g rises through 0; < 0: only where it falls.
    pub direction: f64,
    /// Stop the integration at the first such zero.
    pub terminal: bool,
}

/// A located event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventHit {
    /// Which event (index into the events given).
    pub event: usize,
    /// Where g crosses zero.
    pub t: f64,
    /// The state there (from the dense output).
    pub y: Vec<f64>,
}

/// [`integrate_observed`] with events: after every accepted step each `g` is evaluated at the
/// step's end; where it changes sign (in the event's direction; a start exactly on zero is not a
/// crossing) the zero is located on the step's dense output by the Illinois variant of regula
/// falsi to a few units of the last place of t, and recorded in time order. A terminal event
/// ends the integration there: the trajectory stops at the event (outputs after it are not
/// produced; with `t_eval` empty the event state is the last output).
///
/// # Cost and accuracy
/// One g evaluation per event per step; the dense output costs nothing for Dopri5 and 3
/// right-hand-side evaluations for DOP853, only in steps that hold an output point or a
/// crossing. The zero is that of the interpolant, whose error is of the method's dense order
/// (4 and 7) in h: within the integration tolerance of the true crossing for transversal zeros
/// (property-tested against closed forms). Two zeros inside one step (g touching zero twice) are
/// not seen: limit `max_step` where that matters.
///
/// # Errors
/// As [`integrate`]; a non-finite g value is [`OdeError::NonFinite`] (index = the event's
/// number).
#[allow(clippy::too_many_arguments)]
pub fn integrate_events<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    t_eval: &[f64],
    opts: &OdeOptions,
    events: &mut [Event<'_>],
    observer: &mut dyn FnMut(f64),
) -> Result<(OdeOutcome, Vec<EventHit>), OdeError> {
    let n = sys.dim();
    validate(n, t0, y0, t_end, t_eval, opts)?;
    let (mut out, mut next_out) = initial_outputs(n, t0, y0, t_eval);
    let mut hits: Vec<EventHit> = Vec::new();
    let mut g_prev = initial_event_values(events, t0, y0)?;
    let mut st = Stepper::new(sys, t0, y0, t_end, opts)?;
    let mut steps = 0usize;
    while st.t < t_end {
        if steps >= opts.max_steps {
            return Err(OdeError::TooManySteps { t: st.t, steps });
        }
        let span = st.step(t_end, opts, &mut out.stats)?;
        steps += 1;
        let mut dense: Option<Dense> = None;
        // events in (t, t_new]
        let stop: Option<(f64, Vec<f64>)> = if events.is_empty() {
            None
        } else {
            st.locate_events(events, &mut g_prev, &mut hits, &mut dense, span)?
        };
        st.emit_outputs(
            &mut out,
            t_eval,
            &mut next_out,
            &mut dense,
            stop.as_ref(),
            span,
        );
        if stop.is_some() {
            steps_done(&mut out, steps, st.cnt.n);
            return Ok((out, hits));
        }
        st.t = span.t_new;
        observer(st.t);
        std::mem::swap(&mut st.y, &mut st.y_new);
        std::mem::swap(&mut st.f, &mut st.f_new);
    }
    steps_done(&mut out, steps, st.cnt.n);
    Ok((out, hits))
}

/// Checks the dimension of y0, the interval, the options and the output times of
/// [`integrate_events`].
fn validate(
    n: usize,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    t_eval: &[f64],
    opts: &OdeOptions,
) -> Result<(), OdeError> {
    let method = opts.method;
    if y0.len() != n {
        return Err(OdeError::Dimension {
            expected: n,
            found: y0.len(),
        });
    }
    let bad = |what, value, why| Err(OdeError::BadParameter { what, value, why });
    if !t0.is_finite() {
        return bad("t0", t0, "must be finite");
    }
    if !(t_end.is_finite() && t_end > t0) {
        return bad("t_end", t_end, "must be finite and greater than t0");
    }
    if !(opts.rtol.is_finite() && opts.rtol >= 0.0) {
        return bad("rtol", opts.rtol, "must be finite and >= 0");
    }
    if !(opts.atol.is_finite() && opts.atol >= 0.0) || (opts.rtol == 0.0 && opts.atol == 0.0) {
        return bad(
            "atol",
            opts.atol,
            "must be finite and >= 0, and rtol and atol not both 0",
        );
    }
    if !(opts.max_step > 0.0) {
        return bad("max_step", opts.max_step, "must be > 0");
    }
    if let Some(h) = opts.step {
        if !(h.is_finite() && h > 0.0) {
            return bad("step", h, "must be finite and > 0");
        }
    } else if method == OdeMethod::Rk4 {
        return bad("step", f64::NAN, "RK4 needs a fixed step");
    }
    if let Some(i) = first_nonfinite(y0) {
        return Err(OdeError::NonFinite { t: t0, index: i });
    }
    let mut last = t0;
    for (i, &t) in t_eval.iter().enumerate() {
        if !(t >= last && t <= t_end) {
            return Err(OdeError::BadOutputTime { index: i, t });
        }
        last = t;
    }
    Ok(())
}

/// The outcome holding the outputs at t0, and the index of the next output time.
fn initial_outputs(n: usize, t0: f64, y0: &[f64], t_eval: &[f64]) -> (OdeOutcome, usize) {
    let mut out = OdeOutcome {
        dim: n,
        t: Vec::new(),
        y: Vec::new(),
        stats: Stats::default(),
    };
    let mut next_out = 0;
    // outputs at t0
    if t_eval.is_empty() {
        out.t.push(t0);
        out.y.extend_from_slice(y0);
    } else {
        while next_out < t_eval.len() && t_eval[next_out] == t0 {
            out.t.push(t0);
            out.y.extend_from_slice(y0);
            next_out += 1;
        }
    }
    (out, next_out)
}

/// Every event function's value at `(t0, y0)`.
fn initial_event_values(
    events: &mut [Event<'_>],
    t0: f64,
    y0: &[f64],
) -> Result<Vec<f64>, OdeError> {
    let mut g_prev = Vec::with_capacity(events.len());
    for (i, e) in events.iter_mut().enumerate() {
        let g = (e.g)(t0, y0);
        if !g.is_finite() {
            return Err(OdeError::NonFinite { t: t0, index: i });
        }
        g_prev.push(g);
    }
    Ok(g_prev)
}

/// One accepted step: from t to `t_new = t + h`.
#[derive(Clone, Copy)]
struct StepSpan {
    t: f64,
    h: f64,
    t_new: f64,
}

/// The integration state: the method's stages, the current point `(t, y, f)`, the step being
/// tried `(y_new, f_new)` and the controller's next step size.
struct Stepper<'a, S: OdeSystem> {
    method: OdeMethod,
    stages: usize,
    cnt: Counter<'a, S>,
    k: Vec<Vec<f64>>,
    t: f64,
    y: Vec<f64>,
    f: Vec<f64>,
    y_new: Vec<f64>,
    f_new: Vec<f64>,
    tmp: Vec<f64>,
    h_abs: f64,
    exponent: f64,
}

impl<'a, S: OdeSystem> Stepper<'a, S> {
    /// The stage buffers, f(t0, y0) and the first step size.
    fn new(
        sys: &'a mut S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        opts: &OdeOptions,
    ) -> Result<Self, OdeError> {
        let method = opts.method;
        let n = y0.len();
        let mut cnt = Counter { sys, n: 0 };
        let (stages, q) = match method {
            OdeMethod::Dopri5 => (6, 4),
            OdeMethod::Dop853 => (DOP853_STAGES, 7),
            OdeMethod::Rk4 => (4, 3),
        };
        let ext = if method == OdeMethod::Dop853 {
            DOP853_STAGES_EXTENDED
        } else {
            stages + 1
        };
        let k: Vec<Vec<f64>> = vec![vec![0.0; n]; ext];
        let y = y0.to_vec();
        let t = t0;
        let mut f = vec![0.0; n];
        cnt.f(t, &y, &mut f);
        if let Some(i) = first_nonfinite(&f) {
            return Err(OdeError::NonFinite { t, index: i });
        }
        let h_abs = match opts.step {
            Some(h) => h,
            None => initial_step(&mut cnt, t, &y, &f, t_end - t0, opts, q),
        }
        .min(opts.max_step);
        Ok(Stepper {
            method,
            stages,
            cnt,
            k,
            t,
            y,
            f,
            y_new: vec![0.0; n],
            f_new: vec![0.0; n],
            tmp: vec![0.0; n],
            h_abs,
            exponent: -1.0 / (q as f64 + 1.0),
        })
    }

    /// One accepted step from t: tries steps, shrinking the rejected ones, until the error
    /// test passes (or the step is fixed); returns the step and sets the next step size.
    fn step(
        &mut self,
        t_end: f64,
        opts: &OdeOptions,
        stats: &mut Stats,
    ) -> Result<StepSpan, OdeError> {
        let t = self.t;
        let n = self.y.len();
        let min_step = 10.0 * ulp(t);
        let mut rejected = false;
        loop {
            if self.h_abs < min_step {
                return Err(OdeError::StepTooSmall { t, h: self.h_abs });
            }
            let t_new = if t + self.h_abs >= t_end {
                t_end
            } else {
                t + self.h_abs
            };
            let h = t_new - t;
            self.attempt(h, t_new)?;
            if opts.step.is_some() {
                return Ok(StepSpan { t, h, t_new });
            }
            let scale: Vec<f64> = (0..n)
                .map(|i| opts.atol + opts.rtol * self.y[i].abs().max(self.y_new[i].abs()))
                .collect();
            let err = error_norm(self.method, &self.k, h, &scale);
            if !err.is_finite() {
                return Err(OdeError::NonFinite { t: t_new, index: 0 });
            }
            if err < 1.0 {
                let mut factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    MAX_FACTOR.min(SAFETY * err.powf(self.exponent))
                };
                if rejected {
                    factor = factor.min(1.0);
                }
                self.h_abs = (self.h_abs * factor).min(opts.max_step);
                return Ok(StepSpan { t, h, t_new });
            }
            self.h_abs *= MIN_FACTOR.max(SAFETY * err.powf(self.exponent));
            rejected = true;
            stats.rejected += 1;
        }
    }

    /// The stages of a step of size h to `t_new`, the new state `y_new` and `f_new = f(t_new,
    /// y_new)` (kept as the last stage).
    fn attempt(&mut self, h: f64, t_new: f64) -> Result<(), OdeError> {
        let (method, stages, n, t) = (self.method, self.stages, self.y.len(), self.t);
        let (k, y, tmp) = (&mut self.k, &self.y, &mut self.tmp);
        // stages
        k[0].copy_from_slice(&self.f);
        for s in 1..stages {
            for i in 0..n {
                let mut acc = 0.0;
                for (j, kj) in k.iter().enumerate().take(s) {
                    let a = coef_a(method, s, j);
                    if a != 0.0 {
                        acc += a * kj[i];
                    }
                }
                tmp[i] = y[i] + h * acc;
            }
            let ts = t + coef_c(method, s) * h;
            self.cnt.f(ts, tmp, &mut k[s]);
        }
        for i in 0..n {
            let mut acc = 0.0;
            for (j, kj) in k.iter().enumerate().take(stages) {
                acc += coef_b(method, j) * kj[i];
            }
            self.y_new[i] = y[i] + h * acc;
        }
        if let Some(i) = first_nonfinite(&self.y_new) {
            return Err(OdeError::NonFinite { t: t_new, index: i });
        }
        self.cnt.f(t_new, &self.y_new, &mut self.f_new);
        if let Some(i) = first_nonfinite(&self.f_new) {
            return Err(OdeError::NonFinite { t: t_new, index: i });
        }
        k[stages].copy_from_slice(&self.f_new);
        Ok(())
    }

    /// The dense output of the step of size h just taken.
    fn dense(&mut self, h: f64) -> Dense {
        Dense::new(
            self.method,
            &mut self.cnt,
            &mut self.k,
            self.t,
            h,
            &self.y,
            &self.y_new,
            &self.f,
            &self.f_new,
        )
    }

    /// The event crossings in the step's `(t, t_new]`, recorded in `hits` in time order; returns the
    /// time and state of the first terminal one, if any.
    fn locate_events(
        &mut self,
        events: &mut [Event<'_>],
        g_prev: &mut [f64],
        hits: &mut Vec<EventHit>,
        dense: &mut Option<Dense>,
        span: StepSpan,
    ) -> Result<Option<(f64, Vec<f64>)>, OdeError> {
        let StepSpan { t, h, t_new } = span;
        let first = hits.len();
        for (i, e) in events.iter_mut().enumerate() {
            let g1 = (e.g)(t_new, &self.y_new);
            if !g1.is_finite() {
                return Err(OdeError::NonFinite { t: t_new, index: i });
            }
            let g0 = g_prev[i];
            g_prev[i] = g1;
            let rises = g0 < 0.0 && g1 >= 0.0;
            let falls = g0 > 0.0 && g1 <= 0.0;
            if !((rises && e.direction >= 0.0) || (falls && e.direction <= 0.0)) {
                continue;
            }
            let d = dense.get_or_insert_with(|| self.dense(h));
            let th = illinois(e, d, i, span, g0, g1)?;
            let te = if th >= 1.0 { t_new } else { t + th * h };
            let ye = if th >= 1.0 {
                self.y_new.clone()
            } else {
                d.eval(th)
            };
            hits.push(EventHit {
                event: i,
                t: te,
                y: ye,
            });
        }
        hits[first..].sort_by(|p, q| p.t.total_cmp(&q.t));
        if let Some(pos) = hits[first..]
            .iter()
            .position(|hit| events[hit.event].terminal)
        {
            hits.truncate(first + pos + 1);
            let last = &hits[first + pos];
            return Ok(Some((last.t, last.y.clone())));
        }
        Ok(None)
    }

    /// Appends the outputs in `(t, t_cut]`, `t_cut` the step's end or the terminal event: that
    /// point when `t_eval` is empty, else the output times there, from the dense output.
    fn emit_outputs(
        &mut self,
        out: &mut OdeOutcome,
        t_eval: &[f64],
        next_out: &mut usize,
        dense: &mut Option<Dense>,
        stop: Option<&(f64, Vec<f64>)>,
        span: StepSpan,
    ) {
        let StepSpan { t, h, t_new } = span;
        let t_cut = stop.map_or(t_new, |s| s.0);
        // outputs in (t, t_cut]
        if t_eval.is_empty() {
            out.t.push(t_cut);
            out.y
                .extend_from_slice(stop.map_or(&self.y_new[..], |s| &s.1[..]));
        } else if *next_out < t_eval.len() && t_eval[*next_out] <= t_cut {
            let d = dense.get_or_insert_with(|| self.dense(h));
            while *next_out < t_eval.len() && t_eval[*next_out] <= t_cut {
                let te = t_eval[*next_out];
                out.t.push(te);
                if te == t_new {
                    out.y.extend_from_slice(&self.y_new);
                } else {
                    let theta = (te - t) / h;
                    out.y.extend(d.eval(theta));
                }
                *next_out += 1;
            }
        }
    }
}

/// The zero of event `e` (number `index`) on the step, as θ in [0, 1] of its dense output `d`,
/// from `g0` at θ = 0 and `g1` at θ = 1.
fn illinois(
    e: &mut Event<'_>,
    d: &Dense,
    index: usize,
    span: StepSpan,
    g0: f64,
    g1: f64,
) -> Result<f64, OdeError> {
    let StepSpan { t, h, t_new } = span;
    // Illinois regula falsi on theta in [0, 1]
    let (mut a, mut b, mut ga, mut gb) = (0.0_f64, 1.0_f64, g0, g1);
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a) * h.abs() <= 4.0 * ulp(t_new) || gb == 0.0 {
            break;
        }
        let mut c = (a * gb - b * ga) / (gb - ga);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let gc = (e.g)(t + c * h, &d.eval(c));
        if !gc.is_finite() {
            return Err(OdeError::NonFinite {
                t: t + c * h,
                index,
            });
        }
        if (gc < 0.0) == (ga < 0.0) && gc != 0.0 {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
    }
    Ok(b)
}

fn steps_done(out: &mut OdeOutcome, steps: usize, evaluations: usize) {
    out.stats.steps = steps;
    out.stats.rhs_evaluations = evaluations;
}

/// The spacing of doubles at |t|.
fn ulp(t: f64) -> f64 {
    let a = t.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

fn coef_a(m: OdeMethod, i: usize, j: usize) -> f64 {
    match m {
        OdeMethod::Dopri5 => DP5_A[i][j],
        OdeMethod::Dop853 => DOP853_A[i][j],
        OdeMethod::Rk4 => {
            if j + 1 == i {
                [0.0, 0.5, 0.5, 1.0][i]
            } else {
                0.0
            }
        }
    }
}

fn coef_c(m: OdeMethod, i: usize) -> f64 {
    match m {
        OdeMethod::Dopri5 => DP5_C[i],
        OdeMethod::Dop853 => DOP853_C[i],
        OdeMethod::Rk4 => [0.0, 0.5, 0.5, 1.0][i],
    }
}

fn coef_b(m: OdeMethod, j: usize) -> f64 {
    match m {
        OdeMethod::Dopri5 => DP5_B[j],
        OdeMethod::Dop853 => DOP853_B[j],
        OdeMethod::Rk4 => [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0][j],
    }
}

fn error_norm(m: OdeMethod, k: &[Vec<f64>], h: f64, scale: &[f64]) -> f64 {
    let n = scale.len();
    match m {
        OdeMethod::Dopri5 => rms(
            (0..n).map(|i| h * (0..7).map(|j| DP5_E[j] * k[j][i]).sum::<f64>() / scale[i]),
            n,
        ),
        OdeMethod::Dop853 => {
            let (mut e5, mut e3) = (0.0, 0.0);
            for i in 0..n {
                let (mut a5, mut a3) = (0.0, 0.0);
                for j in 0..13 {
                    a5 += DOP853_E5[j] * k[j][i];
                    a3 += DOP853_E3[j] * k[j][i];
                }
                e5 += (a5 / scale[i]).powi(2);
                e3 += (a3 / scale[i]).powi(2);
            }
            if e5 == 0.0 && e3 == 0.0 {
                0.0
            } else {
                h.abs() * e5 / ((e5 + 0.01 * e3) * n as f64).sqrt()
            }
        }
        OdeMethod::Rk4 => 0.0,
    }
}

/// Hairer's initial step (SciPy's `select_initial_step`), one evaluation.
fn initial_step<S: OdeSystem>(
    cnt: &mut Counter<'_, S>,
    t0: f64,
    y0: &[f64],
    f0: &[f64],
    span: f64,
    opts: &OdeOptions,
    order: usize,
) -> f64 {
    let n = y0.len();
    let scale: Vec<f64> = y0.iter().map(|y| opts.atol + y.abs() * opts.rtol).collect();
    let d0 = rms((0..n).map(|i| y0[i] / scale[i]), n);
    let d1 = rms((0..n).map(|i| f0[i] / scale[i]), n);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let h0 = h0.min(span);
    let y1: Vec<f64> = (0..n).map(|i| y0[i] + h0 * f0[i]).collect();
    let mut f1 = vec![0.0; n];
    cnt.f(t0 + h0, &y1, &mut f1);
    let d2 = rms((0..n).map(|i| (f1[i] - f0[i]) / scale[i]), n) / h0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / (order as f64 + 1.0))
    };
    let h = (100.0 * h0).min(h1).min(span);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        1e-6f64.min(span)
    }
}

/// The dense output of one step.
enum Dense {
    /// y + h Σ qⱼ θʲ⁺¹ (DP5, Shampine).
    Poly {
        y: Vec<f64>,
        h: f64,
        q: Vec<[f64; 4]>,
    },
    /// DOP853's F rows, evaluated as SciPy's `Dop853DenseOutput`.
    Dop { y: Vec<f64>, fr: Vec<Vec<f64>> },
    /// Cubic Hermite (RK4).
    Hermite {
        y0: Vec<f64>,
        y1: Vec<f64>,
        f0: Vec<f64>,
        f1: Vec<f64>,
        h: f64,
    },
}

impl Dense {
    #[allow(clippy::too_many_arguments)]
    fn new<S: OdeSystem>(
        m: OdeMethod,
        cnt: &mut Counter<'_, S>,
        k: &mut [Vec<f64>],
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
        f: &[f64],
        f_new: &[f64],
    ) -> Dense {
        let n = y.len();
        match m {
            OdeMethod::Dopri5 => Dense::Poly {
                y: y.to_vec(),
                h,
                q: (0..n)
                    .map(|i| {
                        let mut r = [0.0; 4];
                        for (j, kj) in k.iter().enumerate().take(7) {
                            for (p, rp) in r.iter_mut().enumerate() {
                                *rp += kj[i] * DP5_P[j][p];
                            }
                        }
                        r
                    })
                    .collect(),
            },
            OdeMethod::Dop853 => {
                let mut tmp = vec![0.0; n];
                for s in DOP853_STAGES + 1..DOP853_STAGES_EXTENDED {
                    for i in 0..n {
                        let mut acc = 0.0;
                        for (j, kj) in k.iter().enumerate().take(s) {
                            acc += DOP853_A[s][j] * kj[i];
                        }
                        tmp[i] = y[i] + h * acc;
                    }
                    cnt.f(t + DOP853_C[s] * h, &tmp, &mut k[s]);
                }
                let mut fr = vec![vec![0.0; n]; 7];
                for i in 0..n {
                    let dy = y_new[i] - y[i];
                    fr[0][i] = dy;
                    fr[1][i] = h * f[i] - dy;
                    fr[2][i] = 2.0 * dy - h * (f_new[i] + f[i]);
                    for (r, drow) in DOP853_D.iter().enumerate() {
                        let mut acc = 0.0;
                        for (j, kj) in k.iter().enumerate() {
                            acc += drow[j] * kj[i];
                        }
                        fr[3 + r][i] = h * acc;
                    }
                }
                Dense::Dop { y: y.to_vec(), fr }
            }
            OdeMethod::Rk4 => Dense::Hermite {
                y0: y.to_vec(),
                y1: y_new.to_vec(),
                f0: f.to_vec(),
                f1: f_new.to_vec(),
                h,
            },
        }
    }

    fn eval(&self, x: f64) -> Vec<f64> {
        match self {
            Dense::Poly { y, h, q } => y
                .iter()
                .zip(q)
                .map(|(yi, r)| {
                    let mut p = x;
                    let mut s = 0.0;
                    for c in r {
                        s += c * p;
                        p *= x;
                    }
                    yi + h * s
                })
                .collect(),
            Dense::Dop { y, fr } => (0..y.len())
                .map(|i| {
                    let mut v = 0.0;
                    for (idx, row) in fr.iter().rev().enumerate() {
                        v += row[i];
                        v *= if idx % 2 == 0 { x } else { 1.0 - x };
                    }
                    v + y[i]
                })
                .collect(),
            Dense::Hermite { y0, y1, f0, f1, h } => {
                let (h00, h10, h01, h11) = (
                    (1.0 + 2.0 * x) * (1.0 - x) * (1.0 - x),
                    x * (1.0 - x) * (1.0 - x),
                    x * x * (3.0 - 2.0 * x),
                    x * x * (x - 1.0),
                );
                (0..y0.len())
                    .map(|i| h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i])
                    .collect()
            }
        }
    }
}
