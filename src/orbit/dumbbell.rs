//! The dumbbell-stabilised beam along the local horizontal (NASA CR-169360 eqs 4.28–4.30,
//! after Bainum & Kumar 1980): pitch θ of the beam, angle α of a rigid dumbbell hinged at the
//! beam's centre of mass through a torsional spring k and a viscous damper c, and the beam's
//! first two transverse modes εₙ, with the solar forcing of eq 4.24.

use crate::beam::{BeamError, FreeFreeMode};
use crate::ode::OdeSystem;

/// Eqs 4.28–4.30, nondimensional (τ = ω_c t, k̄ = k/(J_y ω_c²), c̄ = c/(J_y ω_c)), two modes:
///
/// `θ″ + c̄θ′ + (k̄ − 3)θ − c̄α′ − k̄α + h = c_θ ε₁ sin τ cos τ`,
/// `α″ + c₁c̄α′ + (c₁k̄ + 3)α − c₁c̄θ′ − c₁k̄θ − c₁h = 0`,
/// `εₙ″ + (ωₙ² − 3)εₙ − {k̄(α − θ) + c̄(α′ − θ′)} Cₙ j + Σₘ (c̄εₘ′ + k̄εₘ) Cₘ Cₙ j = cₙ εₙ cos² τ`,
///
/// with `h = Σₙ (c̄εₙ′ + k̄εₙ) Cₙ`, `Cₙ = dφₙ/dξ` at the hinge (the beam's centre),
/// `j = J_y/(Mₙ l²)` (1/12 for a uniform beam with Mₙ = m, the report's "Mₙ = mass of the beam"),
/// `c₁ = J_y/I_d`, and the sun's incidence θ₁ = τ as in eq 4.24 ("the forcing terms are the
/// same"). State `[θ, θ′, α, α′, ε₁, ε₁′, ε₂, ε₂′]`.
///
/// The report prints none of k̄, c̄, c₁ (they are in its Ref. 2); they are inputs here, with no
/// defaults.
///
/// # Large amplitude (Fig. 4.15)
/// For Fig. 4.15 (pitch near 12°) the report used "the original non-linear equations of
/// motion" of its Ref. 2, which it does not print. With [`DumbbellBeam::large_amplitude`] the
/// terms that the small-angle assumption linearised are kept exact — derived here, not taken
/// from Ref. 2:
/// * the gravity-gradient torque on the beam along the local horizontal, `3θ → (3/2) sin 2θ`
///   (the beam's axis at π/2 + θ from the local vertical: −(3/2) sin 2(π/2 + θ));
/// * that on the dumbbell along the local vertical, `3α → (3/2) sin 2α`;
/// * the in-plane modes' softening by the tidal field and the rotation of the beam frame,
///   `3 → (1 + θ′)² − 1 + 3 cos²θ` (the tidal acceleration ω²(3 (r̂·ρ) r̂ − ρ) projected on the
///   beam's transverse direction, which makes the angle θ with r̂, plus the centrifugal
///   acceleration of a frame turning at ω(1 + θ′));
/// * the sun's incidence on the pitched beam, `θ₁ = τ → τ + θ` (the sun is fixed inertially and
///   the beam's inertial angle is τ + θ).
///
/// Still neglected, as in the linear equations: the deformation's change of the pitch inertia
/// and the Coriolis coupling to axial motion (both second order in εₙ, below 10⁻⁴ relative for
/// εₙ ≤ 0.01), and the hinge stays a linear spring and damper. For small θ, α and θ′ the two
/// forms agree to second order (tested).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DumbbellBeam {
    /// k̄.
    pub hinge_stiffness: f64,
    /// c̄.
    pub hinge_damping: f64,
    /// c₁ = J_y/I_d.
    pub inertia_ratio: f64,
    /// j = J_y/(Mₙ l²).
    pub beam_inertia: f64,
    /// Cₙ, the modal slopes at the hinge.
    pub slopes: [f64; 2],
    /// ωₙ.
    pub omega: [f64; 2],
    /// c_θ of the solar pitch torque (the report: 3.6).
    pub pitch_coefficient: f64,
    /// cₙ of the modal forces (the report: 3.001e-2, 1.563e-4).
    pub modal_coefficients: [f64; 2],
    /// Sun incidence θ₁ = `sun.0` · τ + `sun.1` (the report: (1, 0); see
    /// [`super::LocalVerticalBeam::sun`]).
    pub sun: (f64, f64),
    /// Keep the gravity-gradient, frame-rotation and incidence terms exact (see above) instead
    /// of the small-angle forms of eqs 4.28–4.30.
    pub large_amplitude: bool,
}

/// The slopes dφₙ/dξ at ξ = ½ of the first two free-free elastic modes, unit modal mass
/// (∫₀¹φ² dξ = 1, so Mₙ = m): mode 1 is symmetric (slope 0 to rounding), mode 2 antisymmetric.
///
/// # Errors
/// Never for modes 1 and 2 (the beam kernel's errors are passed on).
pub fn free_free_hinge_slopes() -> Result<[f64; 2], BeamError> {
    let s1 = FreeFreeMode::elastic(1)?.shape(0.5)?.slope;
    let s2 = FreeFreeMode::elastic(2)?.shape(0.5)?.slope;
    Ok([s1, s2])
}

impl DumbbellBeam {
    /// The linear, unforced part as a first-order matrix (row-major 8 × 8): the oracle of the
    /// property tests (free responses by the matrix exponential).
    pub fn unforced_matrix(&self) -> [[f64; 8]; 8] {
        let mut m = [[0.0; 8]; 8];
        let mut unit = [0.0; 8];
        let mut dy = [0.0; 8];
        let mut s = *self;
        s.large_amplitude = false;
        s.pitch_coefficient = 0.0;
        s.modal_coefficients = [0.0, 0.0];
        for j in 0..8 {
            unit.fill(0.0);
            unit[j] = 1.0;
            s.rhs(0.0, &unit, &mut dy);
            for i in 0..8 {
                m[i][j] = dy[i];
            }
        }
        m
    }
}

impl OdeSystem for DumbbellBeam {
    fn dim(&self) -> usize {
        8
    }
    fn rhs(&mut self, tau: f64, y: &[f64], dy: &mut [f64]) {
        let (k, c, c1, jb) = (
            self.hinge_stiffness,
            self.hinge_damping,
            self.inertia_ratio,
            self.beam_inertia,
        );
        let (th, dth, al, dal) = (y[0], y[1], y[2], y[3]);
        let e = [y[4], y[6]];
        let de = [y[5], y[7]];
        let h: f64 = (0..2)
            .map(|n| (c * de[n] + k * e[n]) * self.slopes[n])
            .sum();
        // gravity gradient on the beam and the dumbbell, the modes' softening, the incidence
        let (gg_beam, gg_dumbbell, soft, incidence) = if self.large_amplitude {
            (
                1.5 * (2.0 * th).sin(),
                1.5 * (2.0 * al).sin(),
                (1.0 + dth).powi(2) - 1.0 + 3.0 * th.cos().powi(2),
                self.sun.0 * tau + self.sun.1 + th,
            )
        } else {
            (3.0 * th, 3.0 * al, 3.0, self.sun.0 * tau + self.sun.1)
        };
        let (s, co) = incidence.sin_cos();
        dy[0] = dth;
        dy[1] = -c * dth - k * th + gg_beam + c * dal + k * al - h
            + self.pitch_coefficient * e[0] * s * co;
        dy[2] = dal;
        dy[3] = -c1 * c * dal - c1 * k * al - gg_dumbbell + c1 * c * dth + c1 * k * th + c1 * h;
        let hinge = k * (al - th) + c * (dal - dth);
        for n in 0..2 {
            dy[4 + 2 * n] = de[n];
            dy[5 + 2 * n] = -(self.omega[n].powi(2) - soft) * e[n] + hinge * self.slopes[n] * jb
                - h * self.slopes[n] * jb
                + self.modal_coefficients[n] * e[n] * co * co;
        }
    }
}
