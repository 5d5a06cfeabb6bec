//! Grid-point geometry: cylindrical to Cartesian coordinates and the report's subroutine DCS
//! (NASA CR-169360 §VI.4: "given the radius of the circles and the Z component of their
//! centers, computes the Cartesian coordinates of the nodal points on the circles").

/// `(r, θ, z)` with θ in degrees (counter-clockwise from +x about +z) to `(x, y, z)`.
///
/// # Examples
/// ```
/// let p = flexspace::model::geometry::cylindrical_to_cartesian(2.0, 90.0, 3.0);
/// assert!((p[0]).abs() < 1e-15 && (p[1] - 2.0).abs() < 1e-15 && p[2] == 3.0);
/// ```
pub fn cylindrical_to_cartesian(r: f64, theta_deg: f64, z: f64) -> [f64; 3] {
    let (s, c) = theta_deg.to_radians().sin_cos();
    [r * c, r * s, z]
}

/// Points on a ring (the report's subroutine DCS): `count` points at equal angles starting at
/// `start_deg`, radius `radius`, in the plane z = `z` about the z axis (24 points at 15° for the
/// Hoop/Column circles).
///
/// # Examples
/// ```
/// let pts = flexspace::model::geometry::ring(1.0, 0.5, 24, 0.0);
/// assert_eq!(pts.len(), 24);
/// assert!((pts[6][1] - 1.0).abs() < 1e-15); // 6 x 15 deg = 90 deg
/// ```
pub fn ring(radius: f64, z: f64, count: usize, start_deg: f64) -> Vec<[f64; 3]> {
    (0..count)
        .map(|i| cylindrical_to_cartesian(radius, start_deg + 360.0 * i as f64 / count as f64, z))
        .collect()
}
