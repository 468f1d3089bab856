//! Parallel bond (Potyondy & Cundall 2004, PFC "linearpbond"; physics.md section 1, "Parallel bond").
//!
//! In 2D a bond of radius Rb = lambda min(R_i, R_j) has area Ab = 2 Rb t and inertia Ib = (2/3) Rb^3 t.
//! Its forces grow incrementally from zero at installation; it breaks in tension when
//! Fn/Ab + beta |M| Rb / Ib reaches the tensile strength, else in shear when |Fs|/Ab reaches
//! c - sigma_n tan(phi_b). Pure functions of one bond; the loop is in `forces`.

use crate::state::THICKNESS;

/// Deformability and geometry of the parallel bond shared by every bond (the user's `ParallelBond`
/// less its strengths, which are per bond so that soft and hard bonds can mix).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParallelBond {
    /// Bond effective modulus Eb*, Pa: kbn = Eb* / (R_i + R_j), per unit area.
    pub modulus: f64,
    /// Normal-to-shear stiffness ratio kbn/kbs, dimensionless.
    pub stiffness_ratio: f64,
    /// Bond radius multiplier lambda, dimensionless.
    pub radius_multiplier: f64,
    /// Moment contribution factor beta in the tensile stress, dimensionless.
    pub moment_factor: f64,
    /// tan of the bond friction angle phi_b (0 gives a constant shear strength).
    pub tan_friction: f64,
}

/// Strengths of one bond, Pa.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondStrength {
    /// Tensile strength sigma_c, Pa.
    pub tensile: f64,
    /// Cohesion c, Pa.
    pub cohesion: f64,
}

/// Geometry and stiffnesses of one bond, fixed at installation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondGeometry {
    /// Bond radius Rb, m.
    pub radius: f64,
    /// Cross-section area Ab = 2 Rb t, m^2.
    pub area: f64,
    /// Second moment of area Ib = (2/3) Rb^3 t, m^4.
    pub inertia: f64,
    /// Normal stiffness kbn Ab, N/m.
    pub kn: f64,
    /// Shear stiffness kbs Ab, N/m.
    pub ks: f64,
    /// Bending stiffness kbn Ib, N m/rad.
    pub km: f64,
}

/// Geometry of a bond between disks of radii `ri`, `rj` (m).
pub fn bond_geometry(b: &ParallelBond, ri: f64, rj: f64) -> BondGeometry {
    let radius = b.radius_multiplier * ri.min(rj);
    let area = 2.0 * radius * THICKNESS;
    let inertia = 2.0 / 3.0 * radius.powi(3) * THICKNESS;
    let kbn = b.modulus / (ri + rj);
    let kbs = kbn / b.stiffness_ratio;
    BondGeometry { radius, area, inertia, kn: kbn * area, ks: kbs * area, km: kbn * inertia }
}

/// Forces carried by one bond.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondLoad {
    /// Normal force, N/m, tension positive (pulls j towards i).
    pub normal: f64,
    /// Shear force on j along s, N/m.
    pub shear: f64,
    /// Bending moment on j (on i it is the opposite), N m/m.
    pub moment: f64,
}

/// One incremental step: `dn`, `ds` the normal and shear relative displacements (m, opening
/// positive), `dtheta` = (omega_j - omega_i) dt (rad).
#[inline]
pub fn update_bond(load: BondLoad, g: &BondGeometry, dn: f64, ds: f64, dtheta: f64) -> BondLoad {
    BondLoad { normal: load.normal + g.kn * dn, shear: load.shear - g.ks * ds, moment: load.moment - g.km * dtheta }
}

/// How a bond failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    Tensile,
    Shear,
}

/// Break test: tension first, then shear (physics.md section 1). Both sides of each test are taken
/// times Ab, so that it runs on forces with one division:
/// sigma >= sigma_c  <=>  Fn + beta |M| Rb Ab / Ib >= sigma_c Ab, and
/// tau >= c - sigma_n tan(phi_b), sigma_n = Fn/Ab capped at sigma_c  <=>
/// |Fs| >= c Ab - min(Fn, sigma_c Ab) tan(phi_b).
#[inline]
pub fn bond_failure(load: &BondLoad, g: &BondGeometry, s: &BondStrength, b: &ParallelBond) -> Option<Failure> {
    let capacity = s.tensile * g.area;
    if load.normal + b.moment_factor * load.moment.abs() * (g.radius * g.area / g.inertia) >= capacity {
        Some(Failure::Tensile)
    } else if load.shear.abs() >= s.cohesion * g.area - load.normal.min(capacity) * b.tan_friction {
        Some(Failure::Shear)
    } else {
        None
    }
}

/// Elastic energy stored in a bond, J/m: Fn^2/(2 kn) + Fs^2/(2 ks) + M^2/(2 km).
#[inline]
pub fn bond_strain_energy(load: &BondLoad, g: &BondGeometry) -> f64 {
    bond_released_energy(load, load, g)
}

/// Elastic energy a bond gives up when it breaks in the step whose update took its load from
/// `before` to `after`, J/m: Fn Fn'/(2 kn) + Fs Fs'/(2 ks) + M M'/(2 km). The leapfrog's kinetic
/// energy 1/2 m v(n-1/2) v(n+1/2) and a spring's F^2/(2k) add up exactly, and the breaking load
/// `after` is never applied: booking its F'^2/(2k) would add half a step's work, F' v dt / 2,
/// that the particles never gave up.
#[inline]
pub fn bond_released_energy(before: &BondLoad, after: &BondLoad, g: &BondGeometry) -> f64 {
    0.5 * (before.normal * after.normal / g.kn + before.shear * after.shear / g.ks + before.moment * after.moment / g.km)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOND: ParallelBond =
        ParallelBond { modulus: 10e9, stiffness_ratio: 2.0, radius_multiplier: 1.0, moment_factor: 1.0, tan_friction: 0.0 };

    #[test]
    fn geometry_of_a_2d_bond() {
        let g = bond_geometry(&BOND, 1e-3, 2e-3);
        assert_eq!(g.radius, 1e-3);
        assert_eq!(g.area, 2e-3);
        assert!((g.inertia - 2.0 / 3.0 * 1e-9).abs() < 1e-24);
        assert!((g.kn - 10e9 / 3e-3 * 2e-3).abs() < 1e-3);
        assert!((g.ks - g.kn / 2.0).abs() < 1e-3);
    }

    #[test]
    fn tension_then_shear_failure() {
        let g = bond_geometry(&BOND, 1e-3, 1e-3);
        let s = BondStrength { tensile: 10e6, cohesion: 5e6 };
        let below = BondLoad { normal: 0.99 * 10e6 * g.area, ..Default::default() };
        assert_eq!(bond_failure(&below, &g, &s, &BOND), None);
        let at = BondLoad { normal: 10e6 * g.area, ..Default::default() };
        assert_eq!(bond_failure(&at, &g, &s, &BOND), Some(Failure::Tensile));
        // A moment alone reaches the tensile strength at |M| = sigma_c Ib / (beta Rb).
        let bent = |f: f64| BondLoad { moment: f * 10e6 * g.inertia / g.radius, ..Default::default() };
        assert_eq!(bond_failure(&bent(0.999), &g, &s, &BOND), None);
        assert_eq!(bond_failure(&bent(1.001), &g, &s, &BOND), Some(Failure::Tensile));
        let sheared = BondLoad { shear: -5e6 * g.area, ..Default::default() };
        assert_eq!(bond_failure(&sheared, &g, &s, &BOND), Some(Failure::Shear));
    }

    #[test]
    fn compression_strengthens_shear_with_friction_angle() {
        let b = ParallelBond { tan_friction: 0.5, ..BOND };
        let g = bond_geometry(&b, 1e-3, 1e-3);
        let s = BondStrength { tensile: 10e6, cohesion: 5e6 };
        // 4 MPa of compression raises the shear strength to 5 + 0.5 * 4 = 7 MPa.
        let load = |shear_mpa: f64| BondLoad { normal: -4e6 * g.area, shear: shear_mpa * 1e6 * g.area, moment: 0.0 };
        assert_eq!(bond_failure(&load(6.9), &g, &s, &b), None);
        assert_eq!(bond_failure(&load(7.1), &g, &s, &b), Some(Failure::Shear));
        // Tension weakens it, but never below c - sigma_c tan(phi_b) = 0 here: 9.9 MPa of tension
        // leaves 0.05 MPa of shear strength.
        let pulled = |shear_mpa: f64| BondLoad { normal: 9.9e6 * g.area, shear: shear_mpa * 1e6 * g.area, moment: 0.0 };
        assert_eq!(bond_failure(&pulled(0.04), &g, &s, &b), None);
        assert_eq!(bond_failure(&pulled(0.06), &g, &s, &b), Some(Failure::Shear));
    }
}
