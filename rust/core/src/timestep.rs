//! Critical time step of the explicit scheme (physics.md section 1, "Time step").
//!
//! dt_crit = min over free particles of sqrt(m / k_tran) and sqrt(I / k_rot), where k_tran sums
//! kn + kbn Ab and k_rot sums kbn Ib + (ks + kbs Ab) R^2 over the particle's touching contacts and
//! intact bonds. Each disk is also counted as touching one wall, so that an isolated disk, or one the
//! cutter is about to meet, still gets a safe, finite step.

use crate::contact::linear::{pair_stiffness, wall_stiffness, LinearContact};
use crate::error::Error;
use crate::kinematics::disk_pair_frame;
use crate::state::{Bond, Contact, Particles};
use crate::validate;

/// Fraction of the critical time step used when the user gives none.
pub const DEFAULT_SAFETY: f64 = 0.8;

/// The smallest fraction of the critical time step a given `dt` may be: below it a run takes over
/// ten thousand steps where one would do, and its step counts outgrow what a run can take.
pub const MIN_DT_FRACTION: f64 = 1e-4;

/// The time step a run takes, s: `given`, checked against the `critical` estimate (above it the run
/// would diverge; under MIN_DT_FRACTION of it, it would crawl), or DEFAULT_SAFETY of the estimate.
pub fn time_step(given: Option<f64>, critical: f64) -> Result<f64, Error> {
    let Some(dt) = given else { return Ok(DEFAULT_SAFETY * critical) };
    validate::positive("dt", "s", dt)?;
    if dt > critical {
        return Err(Error::invalid(
            "dt",
            format!(
                "{dt:.4e} s is above the critical time step {critical:.4e} s (min sqrt(m/k) over the particles, set by the \
                 density, the radii and the contact and bond stiffnesses): the run would diverge"
            ),
        ));
    }
    if dt < MIN_DT_FRACTION * critical {
        return Err(Error::invalid(
            "dt",
            format!(
                "{dt:.4e} s is under {MIN_DT_FRACTION:e} of the critical time step {critical:.4e} s: over ten thousand steps \
                 where one would do; give at least {:e} s",
                MIN_DT_FRACTION * critical
            ),
        ));
    }
    Ok(dt)
}

/// The critical time step estimate, s.
pub fn critical_time_step(p: &Particles, contacts: &[Contact], bonds: &[Bond], law: &LinearContact) -> f64 {
    let n = p.len();
    let mut k_tran = vec![0.0; n];
    let mut k_rot = vec![0.0; n];
    for q in 0..n {
        let (kn, ks) = wall_stiffness(law);
        k_tran[q] += kn;
        k_rot[q] += ks * p.radius[q] * p.radius[q];
    }
    for c in contacts {
        let (i, j) = (c.i as usize, c.j as usize);
        let touching = disk_pair_frame(p.position[i], p.position[j], p.radius[i], p.radius[j]).is_some_and(|f| f.gap < 0.0);
        if touching {
            let (kn, ks) = pair_stiffness(law, p.radius[i], p.radius[j]);
            for q in [i, j] {
                k_tran[q] += kn;
                k_rot[q] += ks * p.radius[q] * p.radius[q];
            }
        }
    }
    for b in bonds.iter().filter(|b| b.intact) {
        for q in [b.i as usize, b.j as usize] {
            k_tran[q] += b.geometry.kn;
            k_rot[q] += b.geometry.km + b.geometry.ks * p.radius[q] * p.radius[q];
        }
    }
    let dt = |q: usize| (p.mass[q] / k_tran[q]).sqrt().min((p.inertia[q] / k_rot[q]).sqrt());
    let free = (0..n).filter(|&q| !p.fixed[q]).map(dt).fold(f64::INFINITY, f64::min);
    // With every particle fixed nothing is integrated; still give the step their stiffness implies.
    if free.is_finite() {
        free
    } else {
        (0..n).map(dt).fold(f64::INFINITY, f64::min)
    }
}
