//! Geometry and relative motion of one interface between two bodies (physics.md section 1).
//!
//! Body i and body j (a disk or a wall) meet on the line of centres. The normal points from i to j,
//! the shear direction is s = (-n_y, n_x), and the contact point sits in the middle of the overlap
//! (or gap), at distance `arm_i` from the centre of i and `arm_j` from the centre of j. Contact and
//! bond laws work in this frame with scalar components, so the shear force turns with the pair.

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairFrame {
    /// Unit normal from i to j.
    pub normal: [f64; 2],
    /// Surface gap |x_j - x_i| - (R_i + R_j), m (negative = overlap).
    pub gap: f64,
    /// Distance from the centre of i to the contact point, m.
    pub arm_i: f64,
    /// Distance from the centre of j to the contact point, m.
    pub arm_j: f64,
}

/// Frame of the disk pair (x_i, R_i), (x_j, R_j); None when the centres coincide.
#[inline]
pub fn disk_pair_frame(xi: [f64; 2], xj: [f64; 2], ri: f64, rj: f64) -> Option<PairFrame> {
    let d = [xj[0] - xi[0], xj[1] - xi[1]];
    let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if dist == 0.0 {
        return None;
    }
    let gap = dist - ri - rj;
    Some(PairFrame { normal: [d[0] / dist, d[1] / dist], gap, arm_i: ri + 0.5 * gap, arm_j: rj + 0.5 * gap })
}

/// Shear direction of a frame: the normal turned 90 degrees counter-clockwise.
#[inline]
pub fn shear_direction(f: &PairFrame) -> [f64; 2] {
    [-f.normal[1], f.normal[0]]
}

/// Velocity of j's surface relative to i's at the contact point, as (normal, shear) components, m/s.
/// Spin enters through omega x r: v_c,i = v_i + omega_i arm_i s and v_c,j = v_j - omega_j arm_j s.
#[inline]
pub fn relative_velocity(f: &PairFrame, vi: [f64; 2], wi: f64, vj: [f64; 2], wj: f64) -> (f64, f64) {
    let s = shear_direction(f);
    let dv = [vj[0] - vi[0], vj[1] - vi[1]];
    let vn = dv[0] * f.normal[0] + dv[1] * f.normal[1];
    let vs = dv[0] * s[0] + dv[1] * s[1] - (wi * f.arm_i + wj * f.arm_j);
    (vn, vs)
}

/// What one interface does to its two bodies: the force on j (the force on i is its opposite) and
/// the moment on each about its own centre.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairLoad {
    /// Force on j, N/m.
    pub force_j: [f64; 2],
    /// Moment on i, N m/m.
    pub torque_i: f64,
    /// Moment on j, N m/m.
    pub torque_j: f64,
}

/// Load of an interface pushing j with `normal` along n and `shear` along s, plus a couple
/// `moment` on j (and -moment on i). The contact-point force gives each body (x_c - x_k) x F.
#[inline]
pub fn pair_load(f: &PairFrame, normal: f64, shear: f64, moment: f64) -> PairLoad {
    let s = shear_direction(f);
    PairLoad {
        force_j: [normal * f.normal[0] + shear * s[0], normal * f.normal[1] + shear * s[1]],
        torque_i: -f.arm_i * shear - moment,
        torque_j: -f.arm_j * shear + moment,
    }
}
