//! The rotational-equation and generic-mode coupling terms of NASA CR-169360 eqs 6.6–6.11 in
//! component form, from the coefficients H and L — derived again from the vector integrals of
//! eqs 6.3 and 6.5 (to first order in the elastic displacement q = Σ Aₙφ⁽ⁿ⁾), which corrects
//! the transcription:
//!
//! - eq 6.7, first term: `Äₙ (H_yz − H_zy)` (printed `Ȧₙ`: it is ∫ r₀ × q̈);
//! - eq 6.7, Coriolis bracket: `2Ȧₙ[(H_yy + H_zz) ω_x − H_yx ω_y − H_zx ω_z]` (printed with ω̇:
//!   it is 2∫ r₀ × (ω × q̇));
//! - eq 6.7, centripetal part: `− ω_x ω_y (H_xz + H_zx)` (printed `ω_x ω̇_y`);
//! - eq 6.11: the ω-quadratic terms belong inside `A_m[…]` with the ω̇ terms (∫ φ⁽ⁿ⁾·ω×(ω×q)).
//!
//! Eqs 6.6, 6.8, 6.9 and 6.10 come out as printed. The checks are in `proptests/coupling.rs`:
//! each component form against the vector integral summed point by point.
//!
//! Conventions: `h[α][β] = H_αβ⁽ⁿ⁾`, `l[α][β] = L_αβ⁽ᵐⁿ⁾`, α, β = x, y, z = 0, 1, 2; `m` the
//! symmetric gravity-gradient operator (M₁₁ … M₃₃); ω and ω̇ in body axes; J the principal
//! moments (body axes along the principal axes, as the report assumes).

/// (i, j, k): the cyclic permutations of (x, y, z), for the component that is i.
const CYCLIC: [(usize, usize, usize); 3] = [(0, 1, 2), (1, 2, 0), (2, 0, 1)];

/// R (eq 6.6): Euler's equations, `J_x ω̇_x + (J_z − J_y) ω_y ω_z` and cyclic.
pub fn r_vector(j: [f64; 3], w: [f64; 3], dw: [f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for &(x, y, z) in &CYCLIC {
        out[x] = j[x] * dw[x] + (j[z] - j[y]) * w[y] * w[z];
    }
    out
}

/// G_R (eq 6.8): the rigid gravity-gradient torque, `(J_z − J_y) M₂₃` and cyclic.
pub fn g_r(j: [f64; 3], m: &[[f64; 3]; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for &(x, y, z) in &CYCLIC {
        out[x] = (j[z] - j[y]) * m[y][z];
    }
    out
}

/// Q⁽ⁿ⁾ (eq 6.7, corrected as the module doc says) for mode n with amplitude A, rate Ȧ and
/// acceleration Ä.
pub fn q_vector(
    h: &[[f64; 3]; 3],
    a: f64,
    da: f64,
    dda: f64,
    w: [f64; 3],
    dw: [f64; 3],
) -> [f64; 3] {
    let mut out = [0.0; 3];
    for &(x, y, z) in &CYCLIC {
        let s = h[y][y] + h[z][z];
        out[x] = dda * (h[y][z] - h[z][y])
            + 2.0 * da * (s * w[x] - h[y][x] * w[y] - h[z][x] * w[z])
            + a * (2.0 * s * dw[x] - (h[x][y] + h[y][x]) * dw[y] - (h[z][x] + h[x][z]) * dw[z]
                + 2.0 * w[y] * w[z] * (h[y][y] - h[z][z])
                - w[x] * w[y] * (h[x][z] + h[z][x])
                + w[x] * w[z] * (h[x][y] + h[y][x])
                + (w[z] * w[z] - w[y] * w[y]) * (h[y][z] + h[z][y]));
    }
    out
}

/// G⁽ⁿ⁾ (eq 6.9): the gravity-gradient coupling torque of mode n.
pub fn g_vector(h: &[[f64; 3]; 3], a: f64, m: &[[f64; 3]; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for &(x, y, z) in &CYCLIC {
        out[x] = a
            * ((m[z][z] - m[y][y]) * (h[y][z] + h[z][y]) - m[y][x] * (h[x][z] + h[z][x])
                + m[z][x] * (h[x][y] + h[y][x])
                + 2.0 * m[y][z] * (h[y][y] - h[z][z]));
    }
    out
}

/// The ω-quadratic form shared by eqs 6.10 and 6.11:
/// `Σ_{α<β} ω_αω_β (T_αβ + T_βα) − Σ_α ω_α² (tr T − T_αα)`.
fn omega_quadratic(t: &[[f64; 3]; 3], w: [f64; 3]) -> f64 {
    let mut s = 0.0;
    for &(x, y, z) in &CYCLIC {
        s += w[x] * w[y] * (t[x][y] + t[y][x]) - w[x] * w[x] * (t[y][y] + t[z][z]);
    }
    s
}

/// The ω̇ (or ω) form `v_x (T_yz − T_zy) + v_y (T_zx − T_xz) + v_z (T_xy − T_yx)`.
fn axial(t: &[[f64; 3]; 3], v: [f64; 3]) -> f64 {
    let mut s = 0.0;
    for &(x, y, z) in &CYCLIC {
        s += v[x] * (t[y][z] - t[z][y]);
    }
    s
}

/// Φₙ (eq 6.10), the rigid-rotation forcing 𝒞ₙ of the generic mode equation per unit mass term.
pub fn phi_n(h: &[[f64; 3]; 3], w: [f64; 3], dw: [f64; 3]) -> f64 {
    axial(h, dw) + omega_quadratic(h, w)
}

/// Φₘₙ (eq 6.11, the ω terms inside `A_m[…]`): the coupling of mode m (amplitude A_m, rate
/// Ȧ_m) into the equation of mode n.
pub fn phi_mn(l: &[[f64; 3]; 3], am: f64, dam: f64, w: [f64; 3], dw: [f64; 3]) -> f64 {
    2.0 * dam * axial(l, w) + am * (axial(l, dw) + omega_quadratic(l, w))
}

/// gₙ = Σ_αβ H_αβ M_αβ (the gravity-gradient force on mode n from the rigid body).
pub fn g_n(h: &[[f64; 3]; 3], m: &[[f64; 3]; 3]) -> f64 {
    (0..3)
        .map(|a| (0..3).map(|b| h[a][b] * m[a][b]).sum::<f64>())
        .sum()
}

/// gₘₙ = A_m Σ_αβ L_αβ M_αβ.
pub fn g_mn(l: &[[f64; 3]; 3], am: f64, m: &[[f64; 3]; 3]) -> f64 {
    am * g_n(l, m)
}
