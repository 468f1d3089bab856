//! Stages 2 and 3 of architecture.md (bonds, contacts): the loops that apply the bond and contact
//! laws to every pair. The pair pass runs in parallel and writes one `PairLoad` per pair;
//! particle-wall contacts are few and run serially. step.rs's "walls and sums" then sums both per
//! particle (`gather`).

use rayon::prelude::*;

use crate::bond::parallel::{bond_failure, bond_released_energy, update_bond, ParallelBond};
use crate::contact::linear::{linear_contact, pair_stiffness, spring_energy, wall_stiffness, LinearContact};
use crate::gather::ParticleLoad;
use crate::kinematics::{disk_pair_frame, pair_load, relative_velocity, PairFrame, PairLoad};
use crate::state::{Bond, Contact, Particles};
use crate::wall::{closest_feature, features_adjacent, vertex_is_closest, Wall, WallCandidate, WallContact};

/// Pairs per parallel work item; fixed, so chunked sums are the same on any thread count.
pub const CHUNK: usize = 1024;

/// Marks a Verlet pair without a bond.
pub const NO_BOND: u32 = u32::MAX;

/// What the pair pass found: the bonds that broke (indices, ascending), the elastic energy they
/// released and the energy dissipated by slip and by opening contacts, J/m.
#[derive(Debug, Default)]
pub struct PairTally {
    pub broken: Vec<u32>,
    pub released: f64,
    pub dissipated: f64,
}

/// Bonds and linear contacts over the Verlet pair list, which holds every intact bond's pair. A
/// bonded pair's two interfaces share one frame and one load: the bond's incremental forces and
/// break test first (a bond that breaks carries nothing from this step on and keeps its failure
/// load for the crack log), then the contact while the disks overlap.
///
/// `bond_chunks[c]..bond_chunks[c + 1]` are the bonds of the pairs in chunk c (both lists are sorted
/// by (i, j)), so each parallel work item owns its bonds.
pub fn pair_pass(
    p: &Particles,
    contacts: &mut [Contact],
    bonds: &mut [Bond],
    bond_chunks: &[usize],
    laws: (&LinearContact, Option<&ParallelBond>),
    dt: f64,
    loads: &mut [PairLoad],
) -> PairTally {
    let (contact_law, bond_law) = laws;
    let mut own: Vec<&mut [Bond]> = Vec::with_capacity(bond_chunks.len());
    let (_, mut rest) = bonds.split_at_mut(bond_chunks.first().copied().unwrap_or(0));
    for w in bond_chunks.windows(2) {
        let (mine, later) = rest.split_at_mut(w[1] - w[0]);
        own.push(mine);
        rest = later;
    }
    let tallies: Vec<PairTally> = contacts
        .par_chunks_mut(CHUNK)
        .zip(loads.par_chunks_mut(CHUNK))
        .zip(own.into_par_iter())
        .enumerate()
        .map(|(chunk, ((contacts, loads), bonds))| {
            let first_bond = bond_chunks[chunk];
            let mut tally = PairTally::default();
            for (c, load) in contacts.iter_mut().zip(loads.iter_mut()) {
                *load = PairLoad::default();
                let mut bond = match c.bond {
                    NO_BOND => None,
                    k => Some(&mut bonds[k as usize - first_bond]).filter(|b| b.intact),
                };
                let (i, j) = (c.i as usize, c.j as usize);
                if bond.is_none() && c.shear == 0.0 && apart(p, i, j) {
                    c.normal = 0.0;
                    continue;
                }
                let Some(f) = disk_pair_frame(p.position[i], p.position[j], p.radius[i], p.radius[j]) else {
                    continue;
                };
                let (wi, wj) = (p.angular_velocity[i], p.angular_velocity[j]);
                let (vn, vs) = relative_velocity(&f, p.velocity[i], wi, p.velocity[j], wj);
                let (mut normal, mut shear, mut moment) = (0.0, 0.0, 0.0);
                if let (Some(b), Some(law)) = (bond.as_mut(), bond_law) {
                    let before = b.load;
                    b.load = update_bond(before, &b.geometry, vn * dt, vs * dt, (wj - wi) * dt);
                    if bond_failure(&b.load, &b.geometry, &b.strength, law).is_some() {
                        b.intact = false;
                        tally.broken.push(c.bond);
                        tally.released += bond_released_energy(&before, &b.load, &b.geometry);
                    } else {
                        (normal, shear, moment) = (-b.load.normal, b.load.shear, b.load.moment);
                    }
                }
                if f.gap < 0.0 || c.shear != 0.0 {
                    let (kn, ks) = pair_stiffness(contact_law, p.radius[i], p.radius[j]);
                    let r = linear_contact(-f.gap, vs * dt, c.shear, kn, ks, contact_law.friction);
                    (c.normal, c.shear) = (r.normal, r.shear);
                    tally.dissipated += r.dissipated;
                    normal += r.normal;
                    shear += r.shear;
                } else {
                    c.normal = 0.0;
                }
                *load = pair_load(&f, normal, shear, moment);
            }
            tally
        })
        .collect();
    tallies.into_iter().fold(PairTally::default(), |mut all, t| {
        all.broken.extend(t.broken);
        all.released += t.released;
        all.dissipated += t.dissipated;
        all
    })
}

/// True when disks i and j do not touch (no square root needed).
#[inline]
fn apart(p: &Particles, i: usize, j: usize) -> bool {
    let d = [p.position[j][0] - p.position[i][0], p.position[j][1] - p.position[i][1]];
    let reach = p.radius[i] + p.radius[j];
    d[0] * d[0] + d[1] * d[1] >= reach * reach
}

/// Particle-wall contacts. Sets each wall's force and writes the loads on the particles into
/// `loads`, sorted by particle. `contacts` holds the touching pairs with their shear history, sorted
/// by key, and is replaced by this step's. Returns the energy dissipated, J/m.
pub fn wall_pass(
    p: &Particles,
    walls: &mut [Wall],
    candidates: &[WallCandidate],
    contacts: &mut Vec<WallContact>,
    law: &LinearContact,
    dt: f64,
    loads: &mut Vec<ParticleLoad>,
) -> f64 {
    for w in walls.iter_mut() {
        w.force = [0.0; 2];
    }
    loads.clear();
    let touching = touching_features(p, walls, candidates);
    let mut taken = vec![false; contacts.len()];
    let mut next: Vec<WallContact> = Vec::with_capacity(touching.len());
    let mut dissipated = 0.0;
    for t in &touching {
        let (q, wall) = (t.particle as usize, &mut walls[t.wall as usize]);
        let (x, r) = (p.position[q], p.radius[q]);
        let normal = [(t.point[0] - x[0]) / t.distance, (t.point[1] - x[1]) / t.distance];
        let f = PairFrame { normal, gap: t.distance - r, arm_i: 0.5 * (t.distance + r), arm_j: 0.0 };
        let pair = (t.particle, t.wall);
        let lo = touching.partition_point(|u| (u.particle, u.wall) < pair);
        let hi = touching.partition_point(|u| (u.particle, u.wall) <= pair);
        let shear_old = shear_source(contacts, &taken, wall, t, &touching[lo..hi]).map_or(0.0, |m| {
            taken[m] = true;
            contacts[m].shear
        });
        let (kn, ks) = wall_stiffness(law);
        let (_, vs) = relative_velocity(&f, p.velocity[q], p.angular_velocity[q], wall.velocity, 0.0);
        let res = linear_contact(-f.gap, vs * dt, shear_old, kn, ks, wall.friction);
        dissipated += res.dissipated;
        let load = pair_load(&f, res.normal, res.shear, 0.0);
        wall.force[0] += load.force_j[0];
        wall.force[1] += load.force_j[1];
        let force = [-load.force_j[0], -load.force_j[1]];
        loads.push(ParticleLoad { particle: t.particle, force, torque: load.torque_i });
        next.push(WallContact { particle: t.particle, wall: t.wall, feature: t.feature, normal: res.normal, shear: res.shear });
    }
    // The shear springs of contacts that ended, and were not carried on, give up their energy.
    for (o, _) in contacts.iter().zip(&taken).filter(|(_, &t)| !t) {
        dissipated += spring_energy(o.shear, wall_stiffness(law).1);
    }
    next.sort_unstable_by_key(WallContact::key);
    *contacts = next;
    dissipated
}

/// A feature of a wall a disk overlaps this step: its closest point and the distance to it, m.
struct Touch {
    particle: u32,
    wall: u32,
    feature: u32,
    point: [f64; 2],
    distance: f64,
}

/// The features the disks overlap, in the candidates' order (by particle, wall, segment). A vertex
/// shared by two candidate segments is one feature, met once, and only where it is the closest
/// point of both (`vertex_is_closest`).
fn touching_features(p: &Particles, walls: &[Wall], candidates: &[WallCandidate]) -> Vec<Touch> {
    let mut touching: Vec<Touch> = Vec::with_capacity(candidates.len());
    let mut group = 0;
    for c in candidates {
        if touching.last().is_some_and(|t| (t.particle, t.wall) != (c.particle, c.wall)) {
            group = touching.len();
        }
        let (wall, x, r) = (&walls[c.wall as usize], p.position[c.particle as usize], p.radius[c.particle as usize]);
        let (point, distance, feature) = closest_feature(wall, c.segment as usize, x);
        let is_vertex = feature % 2 == 0;
        if distance >= r
            || distance == 0.0
            || touching[group..].iter().any(|t| (t.particle, t.wall, t.feature) == (c.particle, c.wall, feature))
            || is_vertex && !vertex_is_closest(wall, feature as usize / 2, x)
        {
            continue;
        }
        touching.push(Touch { particle: c.particle, wall: c.wall, feature, point, distance });
    }
    touching
}

/// Index in `old` (last step's contacts, sorted by key) of the contact whose shear force the contact
/// `t` carries on: its own feature's; else, where the disk has just passed onto `t`'s feature from
/// an adjacent one (a face to its end vertex, or back), that feature's contact, if it ended
/// (`group` is what the disk touches on this wall now) and was not carried on already. The
/// closest point moved continuously, and the normal with it, so it is the same contact and keeps
/// its shear spring: without this, a grain sliding round the cutter's tip lost its friction at
/// each passage and built it up again.
fn shear_source(old: &[WallContact], taken: &[bool], wall: &Wall, t: &Touch, group: &[Touch]) -> Option<usize> {
    let pair = (t.particle, t.wall);
    let from = old.partition_point(|o| (o.particle, o.wall) < pair);
    let same_pair = (from..old.len()).take_while(|&m| (old[m].particle, old[m].wall) == pair);
    let own = same_pair.clone().find(|&m| old[m].feature == t.feature);
    own.or_else(|| {
        same_pair
            .into_iter()
            .find(|&m| !taken[m] && group.iter().all(|u| u.feature != old[m].feature) && features_adjacent(wall, old[m].feature, t.feature))
    })
}
