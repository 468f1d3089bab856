//! Linear contact with Coulomb friction and incremental shear (PFC "linear" model; physics.md
//! section 1, "Linear contact"). Pure functions of one pair, and the stress a packing's overlaps
//! lock in; the step's loops are in `forces`.

use crate::neighbor::grid::pairs_within;
use crate::state::THICKNESS;

/// Deformability and friction of the linear contact (the user's `LinearContact`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinearContact {
    /// Effective modulus E*, Pa: kn = A E* / L.
    pub modulus: f64,
    /// Normal-to-shear stiffness ratio kn/ks, dimensionless.
    pub stiffness_ratio: f64,
    /// Coulomb friction coefficient mu, dimensionless.
    pub friction: f64,
}

/// Normal and shear stiffness of a disk-disk contact, N/m: kn = A E*/L with A = 2 min(R_i, R_j) t and
/// L = R_i + R_j; ks = kn / kratio.
#[inline]
pub fn pair_stiffness(c: &LinearContact, ri: f64, rj: f64) -> (f64, f64) {
    let kn = normal_stiffness(c.modulus, ri, rj);
    (kn, kn / c.stiffness_ratio)
}

/// Normal stiffness kn = A E*/L of a disk-disk contact of effective modulus `modulus` (Pa), N/m.
#[inline]
pub fn normal_stiffness(modulus: f64, ri: f64, rj: f64) -> f64 {
    2.0 * ri.min(rj) * THICKNESS * modulus / (ri + rj)
}

/// Mean normal stress (Pa) the overlaps of a packing of disks (`positions` m, `radii` m) lock in
/// over its `area` (m^2): (1/2A) sum Fn d over the overlapping pairs, Fn = kn overlap the linear
/// law's force at the distance d between their centres (the contact forces' virial, per unit
/// thickness). What a specimen starts its test from.
pub fn locked_in_stress(positions: &[[f64; 2]], radii: &[f64], modulus: f64, area: f64) -> f64 {
    let virial: f64 = pairs_within(positions, radii, 0.0)
        .iter()
        .map(|&[i, j]| {
            let (i, j) = (i as usize, j as usize);
            let d = (positions[j][0] - positions[i][0]).hypot(positions[j][1] - positions[i][1]);
            normal_stiffness(modulus, radii[i], radii[j]) * (radii[i] + radii[j] - d) * d
        })
        .sum();
    virial / (2.0 * area * THICKNESS)
}

/// Normal and shear stiffness of a disk-wall contact, N/m: A = 2 R t, L = R, so kn = 2 E* t
/// whatever the radius.
#[inline]
pub fn wall_stiffness(c: &LinearContact) -> (f64, f64) {
    let kn = 2.0 * THICKNESS * c.modulus;
    (kn, kn / c.stiffness_ratio)
}

/// Forces of one contact after one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactForce {
    /// Normal force, N/m, compression positive (pushes j away from i).
    pub normal: f64,
    /// Shear force on j along s, N/m.
    pub shear: f64,
    /// Energy dissipated this step by slip, or released when the contact opens, J/m.
    pub dissipated: f64,
}

/// One step of the linear law.
///
/// `overlap` = -gap (m), `shear_increment` = v_s dt (m), `shear_old` the carried shear force (N/m),
/// `kn`, `ks` in N/m, `friction` = mu. Fn = kn overlap; Fs <- Fs - ks v_s dt, capped at mu Fn. The
/// slip energy is PFC's (Fs_old + Fs_new)/2 times the slip displacement (Fs_trial - Fs_new)/ks; an
/// opening contact gives up its stored shear energy Fs^2/(2 ks).
#[inline]
pub fn linear_contact(overlap: f64, shear_increment: f64, shear_old: f64, kn: f64, ks: f64, friction: f64) -> ContactForce {
    if overlap <= 0.0 {
        return ContactForce { normal: 0.0, shear: 0.0, dissipated: spring_energy(shear_old, ks) };
    }
    let normal = kn * overlap;
    let trial = shear_old - ks * shear_increment;
    let limit = friction * normal;
    if trial.abs() <= limit {
        return ContactForce { normal, shear: trial, dissipated: 0.0 };
    }
    let shear = limit.copysign(trial);
    let dissipated = 0.5 * (shear_old + shear) * (trial - shear) / ks;
    ContactForce { normal, shear, dissipated }
}

/// Energy a linear spring of `stiffness` (N/m) holds under `force` (N/m), J/m: F^2/(2 k). A shear
/// spring gives it up when its contact opens or leaves the lists.
#[inline]
pub fn spring_energy(force: f64, stiffness: f64) -> f64 {
    0.5 * force * force / stiffness
}

/// Elastic energy stored in a linear contact, J/m: Fn^2/(2 kn) + Fs^2/(2 ks).
#[inline]
pub fn contact_strain_energy(normal: f64, shear: f64, kn: f64, ks: f64) -> f64 {
    spring_energy(normal, kn) + spring_energy(shear, ks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_follows_deformability_parameters() {
        let c = LinearContact { modulus: 1e9, stiffness_ratio: 2.0, friction: 0.5 };
        let (kn, ks) = pair_stiffness(&c, 1e-3, 3e-3);
        assert!((kn - 2e-3 * 1e9 / 4e-3).abs() < 1e-6);
        assert_eq!(ks, kn / 2.0);
        assert_eq!(wall_stiffness(&c).0, 2e9);
    }

    #[test]
    fn a_packing_locks_in_the_virial_of_its_overlaps() {
        // Two disks of 1 and 3 mm overlapping by 1 um, a third clear of both: one contact of
        // kn = 2 (1 mm) 1 GPa / 4 mm = 5e8 N/m pushing 500 N/m over 3.999 mm, in 1 cm^2.
        let x = [[0.0, 0.0], [3.999e-3, 0.0], [0.0, 1e-2]];
        let r = [1e-3, 3e-3, 1e-3];
        let want = 5e8 * 1e-6 * 3.999e-3 / (2.0 * 1e-4);
        assert!((locked_in_stress(&x, &r, 1e9, 1e-4) - want).abs() < 1e-12 * want);
        assert_eq!(locked_in_stress(&x[..1], &r[..1], 1e9, 1e-4), 0.0, "no pair, no stress");
    }

    #[test]
    fn elastic_shear_stores_and_slip_dissipates() {
        let f = linear_contact(1e-6, 1e-7, 0.0, 1e9, 1e9, 0.5);
        assert_eq!((f.normal, f.dissipated), (1e3, 0.0));
        assert!((f.shear + 100.0).abs() < 1e-9);
        // Push past the Coulomb limit: the force sits on it and the excess is dissipated.
        let g = linear_contact(1e-6, 1e-6, f.shear, 1e9, 1e9, 0.5);
        assert_eq!(g.shear, -500.0);
        // The trial force -1,100 N/m overshoots the limit by 600 N/m: a slip of 0.6 um under the
        // step's mean force of 300 N/m, 1.8e-4 J/m by hand.
        assert!((g.dissipated - 1.8e-4).abs() < 1e-15, "{}", g.dissipated);
    }

    #[test]
    fn open_contact_carries_nothing() {
        let f = linear_contact(-1e-9, 1e-7, 40.0, 1e9, 1e9, 0.5);
        assert_eq!((f.normal, f.shear), (0.0, 0.0));
        assert!((f.dissipated - 0.5 * 1600.0 / 1e9).abs() < 1e-18);
    }
}
