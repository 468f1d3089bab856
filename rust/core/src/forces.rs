//! Stages 2 and 3 of a step: the loops that apply the bond and contact laws to every pair. Pair
//! passes run in parallel and write one `PairLoad` per pair (summed per particle by `gather`);
//! particle-wall contacts are few and run serially, adding straight into the particle sums.

use rayon::prelude::*;

use crate::bond::parallel::{bond_failure, update_bond, ParallelBond};
use crate::contact::linear::{linear_contact, pair_stiffness, wall_stiffness, LinearContact};
use crate::kinematics::{disk_pair_frame, pair_load, relative_velocity, PairFrame, PairLoad};
use crate::state::{Bond, Contact, Particles};
use crate::wall::{closest_feature, Wall, WallCandidate, WallContact};

/// Pairs per parallel work item; fixed, so chunked sums are the same on any thread count.
pub const CHUNK: usize = 1024;

/// Bonds: incremental forces and moments, then the break test. A bond that breaks carries nothing
/// from this step on and keeps its failure load for the crack log. Returns the indices of the bonds
/// that broke, ascending.
pub fn bond_pass(p: &Particles, bonds: &mut [Bond], law: &ParallelBond, dt: f64, loads: &mut [PairLoad]) -> Vec<u32> {
    let broken: Vec<Vec<u32>> = bonds
        .par_chunks_mut(CHUNK)
        .zip(loads.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(c, (bonds, loads))| {
            let mut broken = Vec::new();
            for (k, (b, load)) in bonds.iter_mut().zip(loads.iter_mut()).enumerate() {
                *load = PairLoad::default();
                if !b.intact {
                    continue;
                }
                let (i, j) = (b.i as usize, b.j as usize);
                let Some(f) = disk_pair_frame(p.position[i], p.position[j], p.radius[i], p.radius[j]) else {
                    continue;
                };
                let (wi, wj) = (p.angular_velocity[i], p.angular_velocity[j]);
                let (vn, vs) = relative_velocity(&f, p.velocity[i], wi, p.velocity[j], wj);
                b.load = update_bond(b.load, &b.geometry, vn * dt, vs * dt, (wj - wi) * dt);
                if bond_failure(&b.load, &b.geometry, &b.strength, law).is_some() {
                    b.intact = false;
                    broken.push((c * CHUNK + k) as u32);
                } else {
                    *load = pair_load(&f, -b.load.normal, b.load.shear, b.load.moment);
                }
            }
            broken
        })
        .collect();
    broken.concat()
}

/// Particle-particle linear contacts over the Verlet list. Returns the energy dissipated by slip
/// and by opening contacts, J/m.
pub fn contact_pass(p: &Particles, contacts: &mut [Contact], law: &LinearContact, dt: f64, loads: &mut [PairLoad]) -> f64 {
    let partial: Vec<f64> = contacts
        .par_chunks_mut(CHUNK)
        .zip(loads.par_chunks_mut(CHUNK))
        .map(|(contacts, loads)| {
            let mut dissipated = 0.0;
            for (c, load) in contacts.iter_mut().zip(loads.iter_mut()) {
                *load = PairLoad::default();
                let (i, j) = (c.i as usize, c.j as usize);
                let Some(f) = disk_pair_frame(p.position[i], p.position[j], p.radius[i], p.radius[j]) else {
                    continue;
                };
                if f.gap >= 0.0 && c.shear == 0.0 {
                    c.normal = 0.0;
                    continue;
                }
                let (kn, ks) = pair_stiffness(law, p.radius[i], p.radius[j]);
                let (_, vs) = relative_velocity(&f, p.velocity[i], p.angular_velocity[i], p.velocity[j], p.angular_velocity[j]);
                let r = linear_contact(-f.gap, vs * dt, c.shear, kn, ks, law.friction);
                (c.normal, c.shear) = (r.normal, r.shear);
                dissipated += r.dissipated;
                if r.normal > 0.0 {
                    *load = pair_load(&f, r.normal, r.shear, 0.0);
                }
            }
            dissipated
        })
        .collect();
    partial.iter().sum()
}

/// Particle-wall contacts. Sets each wall's force and adds the reactions to the particle sums in
/// `p.force` and `p.torque`. `contacts` holds the touching pairs with their shear history, sorted by
/// key, and is replaced by this step's. Returns the energy dissipated, J/m.
pub fn wall_pass(
    p: &mut Particles,
    walls: &mut [Wall],
    candidates: &[WallCandidate],
    contacts: &mut Vec<WallContact>,
    law: &LinearContact,
    dt: f64,
) -> f64 {
    for w in walls.iter_mut() {
        w.force = [0.0; 2];
    }
    let mut next: Vec<WallContact> = Vec::with_capacity(contacts.len());
    let mut dissipated = 0.0;
    // Candidates come sorted by (particle, wall, segment): the contacts of one particle with one
    // wall are the tail of `next` from `group`, where a vertex met twice is skipped.
    let (mut group, mut group_key) = (0, None);
    for c in candidates {
        if group_key != Some((c.particle, c.wall)) {
            (group, group_key) = (next.len(), Some((c.particle, c.wall)));
        }
        let (q, wall) = (c.particle as usize, &mut walls[c.wall as usize]);
        let (x, r) = (p.position[q], p.radius[q]);
        let (point, d, feature) = closest_feature(wall, c.segment as usize, x);
        if d >= r || d == 0.0 || next[group..].iter().any(|o| o.feature == feature) {
            continue;
        }
        let normal = [(point[0] - x[0]) / d, (point[1] - x[1]) / d];
        let f = PairFrame { normal, gap: d - r, arm_i: 0.5 * (d + r), arm_j: 0.0 };
        let key = (c.particle, c.wall, feature);
        let shear_old = contacts.binary_search_by_key(&key, WallContact::key).map_or(0.0, |m| contacts[m].shear);
        let (kn, ks) = wall_stiffness(law, r);
        let (_, vs) = relative_velocity(&f, p.velocity[q], p.angular_velocity[q], wall.velocity, 0.0);
        let res = linear_contact(-f.gap, vs * dt, shear_old, kn, ks, wall.friction);
        dissipated += res.dissipated;
        let load = pair_load(&f, res.normal, res.shear, 0.0);
        wall.force[0] += load.force_j[0];
        wall.force[1] += load.force_j[1];
        p.force[q][0] -= load.force_j[0];
        p.force[q][1] -= load.force_j[1];
        p.torque[q] += load.torque_i;
        next.push(WallContact { particle: c.particle, wall: c.wall, feature, normal: res.normal, shear: res.shear });
    }
    next.sort_unstable_by_key(WallContact::key);
    dissipated += released_shear_energy(contacts, &next, p, law);
    *contacts = next;
    dissipated
}

/// Shear energy given up by wall contacts that ended this step (present in `old`, not in `new`).
fn released_shear_energy(old: &[WallContact], new: &[WallContact], p: &Particles, law: &LinearContact) -> f64 {
    old.iter()
        .filter(|o| new.binary_search_by_key(&o.key(), WallContact::key).is_err())
        .map(|o| {
            let ks = wall_stiffness(law, p.radius[o.particle as usize]).1;
            0.5 * o.shear * o.shear / ks
        })
        .sum()
}
