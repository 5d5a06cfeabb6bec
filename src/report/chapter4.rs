//! Chapter IV §IV.2–IV.4: solar radiation moments, the disturbance model (eq 4.16), the generic
//! modal forces (eqs 4.19–4.22) and the coefficients of eq 4.24.

use std::collections::BTreeMap;

use super::witness::{self, Surface};
use super::{compare, golden_rows, published_number, Computed, Record, ReportError, Witness};
use crate::beam::Mode;
use crate::data::golden;
use crate::solar::{
    linear_generalized_force, radiation_pressure, DeflectedBeam, DisturbanceModel, H0_REPORT,
    SOLAR_IRRADIANCE_IAU2015,
};

/// The report's beam: l = 100 m.
pub const LENGTH: f64 = 100.0;
/// Tip deflection 0.01 l.
pub const TIP: f64 = 0.01 * LENGTH;

/// The report's reflectivity for N_m and the generic forces (εᵣ = 0.5, below eq 4.22).
pub const REFLECTIVITY: f64 = 0.5;

/// The report's disturbance model (eq 4.16) for one mode at δ₀ = 0.01 l and εᵣ = 0.5.
pub fn report_disturbance(mode: usize) -> Result<DisturbanceModel, crate::solar::SolarError> {
    let b = DeflectedBeam::single(LENGTH, Mode::Elastic(mode), TIP)?;
    DisturbanceModel::new(&b, REFLECTIVITY, H0_REPORT)
}

pub(crate) fn reproduce() -> Result<Vec<Record>, ReportError> {
    const FILE: &str = "chapter4.csv";
    let kerr = |e: crate::solar::SolarError| ReportError::Kernel {
        what: "Chapter IV solar loads",
        message: e.to_string(),
    };
    let golden = golden_rows(FILE, golden::CHAPTER4)?;
    let published = |id: &str| published_number(FILE, &golden, id);
    let mut c = BTreeMap::new();
    c.insert(
        "C4.h0".to_string(),
        Computed::num(radiation_pressure(SOLAR_IRRADIANCE_IAU2015)),
    );
    let m1 = report_disturbance(1).map_err(kerr)?;
    let m3 = report_disturbance(3).map_err(kerr)?;
    let at = |x: f64, t: f64| Computed::num(x).with_note(format!("at {:.4} deg", t.to_degrees()));
    let werr = |message: String| ReportError::Kernel {
        what: "Chapter IV witness",
        message,
    };
    // the witnesses: the moments' definitions integrated over the whole (lit) beam, peaks by
    // golden-section search
    let (w_am, _) =
        witness::moment_peak(1, LENGTH, TIP, H0_REPORT, Surface::Absorbing).map_err(werr)?;
    let (w_rm, t_rm) =
        witness::moment_peak(1, LENGTH, TIP, H0_REPORT, Surface::Reflecting).map_err(werr)?;
    let first_order_rm = 2.0 * H0_REPORT * LENGTH * TIP;
    c.insert(
        "C4.N_am".to_string(),
        at(m1.n_am, m1.theta_am).with_witness(
            Witness::num("absorbing_moment_by_quadrature", w_am)
                .reading(witness::transposed_last_two_digits(w_am, 3)),
        ),
    );
    c.insert("C4.N_am_mode3".to_string(), at(m3.n_am, m3.theta_am));
    c.insert(
        "C4.N_rm".to_string(),
        at(m1.n_rm, m1.theta_rm)
            .with_witness(Witness::num("reflecting_moment_by_quadrature", w_rm))
            .with_note(format!(
                "witness peak at {:.4} deg; the first-order value 4 h0 l delta0 / 2 = {first_order_rm:.5e}, {:.2} % above the exact peak",
                t_rm.to_degrees(),
                100.0 * (first_order_rm / w_rm - 1.0)
            )),
    );
    c.insert("C4.N_rm_mode3".to_string(), at(m3.n_rm, m3.theta_rm));
    c.insert(
        "C4.N_rm_mode3_below_mode1".to_string(),
        Computed::text(if m3.n_rm < m1.n_rm { "yes" } else { "no" }).with_note(format!(
            "mode 3 {:.3} % below mode 1",
            100.0 * (1.0 - m3.n_rm / m1.n_rm)
        )),
    );
    let (eps_r, n_m) = (REFLECTIVITY, m1.n_m);
    c.insert(
        "C4.N_m".to_string(),
        Computed::num(n_m).with_witness(Witness::num(
            "eq416_from_witnesses",
            w_am + eps_r * (w_rm - w_am),
        )),
    );
    let (n_am_pub, n_rm_pub) = (published("C4.N_am")?, published("C4.N_rm")?);
    c.insert(
        "C4.N_m_arith".to_string(),
        Computed::num(n_am_pub + eps_r * (n_rm_pub - n_am_pub)),
    );
    // generic forces
    let scale = H0_REPORT * LENGTH * TIP;
    let mut e_lin = [0.0; 4];
    for n in 1..=4usize {
        let e = linear_generalized_force(LENGTH, Mode::Elastic(n), TIP, 0.0, eps_r, H0_REPORT)
            .map_err(kerr)?;
        e_lin[n - 1] = e;
        let w = witness::eq422(n, LENGTH, TIP, 0.0, eps_r, H0_REPORT);
        c.insert(
            format!("C4.E{n}"),
            Computed::num(e)
                .with_witness(Witness::num("eq422_integral_of_mode_shape", w).with_scale(scale)),
        );
        let b = DeflectedBeam::single(LENGTH, Mode::Elastic(n), TIP).map_err(kerr)?;
        let exact = b
            .generalized_forces(0.0, eps_r, H0_REPORT, &[Mode::Elastic(n)])
            .map_err(kerr)?[0];
        c.insert(format!("C4.E{n}_exact"), Computed::num(exact));
    }
    // eq 4.24 with the report's own numbers: c_theta and c_2 from c_1, N_m, E_1, E_2
    let (e1_pub, e2_pub) = (published("C4.E1")?, published("C4.E2")?);
    let c1_pub = published("C4.eq424_c1")?;
    c.insert(
        "C4.eq424_ctheta_from_published".to_string(),
        Computed::num(c1_pub * 0.12 * published("C4.N_m")? / e1_pub),
    );
    c.insert(
        "C4.eq424_c2_from_published".to_string(),
        Computed::num(c1_pub * e2_pub / e1_pub),
    );
    // m ω_c² (per metre of width) implied by the published c_1 and E_1 with M_1 = m
    let m_wc2 = 100.0 * e1_pub / (LENGTH * c1_pub);
    c.insert(
        "C4.eq424_c1".to_string(),
        Computed::num(100.0 * e_lin[0] / (LENGTH * m_wc2)),
    );
    c.insert(
        "C4.eq424_c2".to_string(),
        Computed::num(100.0 * e_lin[1] / (LENGTH * m_wc2)),
    );
    c.insert(
        "C4.eq424_ctheta".to_string(),
        Computed::num(12.0 * n_m / (LENGTH * m_wc2))
            .with_note(format!("m w_c^2 = {m_wc2:.4e} N/m^2")),
    );
    compare(FILE, &golden, c)
}
