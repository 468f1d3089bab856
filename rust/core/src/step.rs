//! One time step: the ordered stages of architecture.md, one line and one comment each. Timing
//! wraps the stages; the physics is in the modules they call.
//!
//! Stages 2 and 3 of architecture.md (bonds, then contacts) run as one pass over the pair list,
//! "pairs" below, with the walls' contacts and the per-particle sums after it ("walls and sums"): a
//! bonded pair is also a contact pair, and evaluating both from one frame with one summed load cut
//! the time of a step on the paper's block by a quarter (benchmarks/RESULTS.md). Within each pair
//! the bond still acts before the contact, so the physics is that of the two stages in order.

use std::time::{Duration, Instant};

use crate::bond::parallel::{bond_failure, Failure};
use crate::error::Error;
use crate::forces;
use crate::gather::{sum_loads, Adjacency, Loads};
use crate::integrate::{motion_pass, MotionTally};
use crate::kinematics::{disk_pair_frame, PairLoad};
use crate::record::{Crack, CrackMode};
use crate::simulation::Simulation;

/// Wall-clock time spent in each stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageTimes {
    pub neighbours: Duration,
    /// Bonds and contacts of the particle pairs.
    pub pairs: Duration,
    /// Particle-wall contacts and the per-particle sums of all loads.
    pub sums: Duration,
    pub motion: Duration,
    /// The pore-pressure update.
    pub fluid: Duration,
    pub records: Duration,
    /// Number of Verlet list builds.
    pub rebuilds: u64,
}

/// Time since `clock`, which restarts.
fn lap(clock: &mut Instant) -> Duration {
    let now = Instant::now();
    let elapsed = now - *clock;
    *clock = now;
    elapsed
}

impl Simulation {
    /// Advances `n` steps. On divergence stops at the bad step; what was recorded is kept.
    pub fn step(&mut self, n: u64) -> Result<(), Error> {
        self.in_pool(|s| {
            let done = (0..n).try_for_each(|_| s.advance());
            // Nothing outside a step sees a fluid update in flight.
            let clock = Instant::now();
            s.collect_fluid();
            s.timers.fluid += clock.elapsed();
            done
        })
    }

    /// The fluid update begun in the last step, if it is still on the GPU.
    fn collect_fluid(&mut self) {
        if let Some(fluid) = &mut self.fluid {
            fluid.finish_update(&self.particles.position, &self.particles.radius);
        }
    }

    fn advance(&mut self) -> Result<(), Error> {
        let dt = self.dt;
        let mut clock = Instant::now();
        // 1. neighbours: rebuild the Verlet lists when a disk or a wall moved more than the skin allows
        if self.verlet.needs_rebuild(&self.walls) {
            self.ledger.friction += self.rebuild_neighbours();
            self.timers.rebuilds += 1;
        }
        self.timers.neighbours += lap(&mut clock);
        // 2. pairs: each pair's bond (forces, moment, break test) and linear contact, from one frame;
        //    the cracks are logged there and then
        let laws = (&self.config.contact, self.config.bond.as_ref());
        let pairs =
            forces::pair_pass(&self.particles, &mut self.contacts, &mut self.bonds, &self.bond_chunks, laws, dt, &mut self.contact_loads);
        self.log_cracks(&pairs.broken);
        self.ledger.bond_break += pairs.released;
        self.timers.pairs += lap(&mut clock);
        // (the fluid update begun last step ran on the GPU meanwhile; its force is needed now)
        self.collect_fluid();
        self.timers.fluid += lap(&mut clock);
        // 3. walls and sums: particle-wall contacts, then every particle's loads in a fixed order
        let dissipated = pairs.dissipated + self.wall_contacts_pass();
        let field = self.fluid.as_ref().map_or(&[][..], |f| &f.force[..]);
        let loads = Loads { adjacency: &self.contact_adjacency, pairs: &self.contact_loads, extra: &self.wall_loads, field };
        sum_loads(&mut self.particles.force, &mut self.particles.torque, loads);
        self.timers.sums += lap(&mut clock);
        // 4. motion: local damping, leapfrog update, fixed particles at their prescribed velocity
        let tally = motion_pass(&mut self.particles, &self.verlet.reference, field, self.config.damping, dt);
        self.timers.motion += lap(&mut clock);
        // 5. fluid: boundary flags, strain rate, pressure update, coupling force for the next step
        if let Some(fluid) = &mut self.fluid {
            fluid.steps_since += 1;
            if fluid.steps_since == fluid.fluid.interval {
                let elapsed = fluid.steps_since as f64 * dt;
                fluid.begin_update(&self.particles.position, &self.particles.radius, elapsed);
            }
        }
        self.timers.fluid += lap(&mut clock);
        // 6. records: wall forces and work, energy ledger, time
        self.record(dissipated, &tally);
        self.timers.records += lap(&mut clock);
        match tally.diverged {
            None => Ok(()),
            Some((particle, why)) => Err(Error::Diverged { step: self.steps - 1, time: self.time - dt, particle, reason: why.to_string() }),
        }
    }

    /// Particle-wall contacts into `wall_loads`; returns the energy they dissipated, J/m.
    fn wall_contacts_pass(&mut self) -> f64 {
        let (law, dt) = (&self.config.contact, self.dt);
        forces::wall_pass(&self.particles, &mut self.walls, &self.wall_candidates, &mut self.wall_contacts, law, dt, &mut self.wall_loads)
    }

    /// Rebuilds the Verlet lists and the contact adjacency (also used once at creation); returns
    /// the shear energy of the pairs that left the list, J/m (`Verlet::rebuild`).
    pub(crate) fn rebuild_neighbours(&mut self) -> f64 {
        let law = &self.config.contact;
        let released = self.verlet.rebuild(&self.particles, &self.walls, &self.bonds, &mut self.contacts, &mut self.wall_candidates, law);
        let c = &self.contacts;
        self.contact_adjacency = Adjacency::build(self.particles.len(), c.len(), |k| (c[k].i, c[k].j));
        self.contact_loads.resize(c.len(), PairLoad::default());
        let b = &self.bonds;
        self.bond_chunks = (0..c.len().div_ceil(forces::CHUNK))
            .map(|k| b.partition_point(|b| (b.i, b.j) < (c[k * forces::CHUNK].i, c[k * forces::CHUNK].j)))
            .chain([b.len()])
            .collect();
        released
    }

    /// Logs the bonds broken this step where they broke: at the positions the pair pass read,
    /// before the motion moves the disks on by a step.
    fn log_cracks(&mut self, broken: &[u32]) {
        for &k in broken {
            let crack = self.crack_event(k as usize);
            if let Some(fluid) = &mut self.fluid {
                fluid.crack(crack.i, crack.j);
            }
            self.cracks.push(crack);
            self.bonds[k as usize].load = Default::default();
        }
    }

    fn record(&mut self, dissipated: f64, tally: &MotionTally) {
        let dt = self.dt;
        for (wall, history) in self.walls.iter_mut().zip(&mut self.wall_history) {
            let supplied = -(wall.force[0] * wall.velocity[0] + wall.force[1] * wall.velocity[1]) * dt;
            self.ledger.boundary_work += supplied;
            wall.advance(dt);
            history.accumulate(wall, self.time + dt, self.config.record_interval);
        }
        self.ledger.kinetic = tally.kinetic;
        self.ledger.damping += tally.damping;
        self.ledger.friction += dissipated;
        self.ledger.boundary_work += tally.boundary_work;
        self.ledger.fluid_work += tally.fluid_work;
        self.verlet.max_drift2 = tally.max_drift2;
        self.time += dt;
        self.steps += 1;
    }

    /// The crack event of bond `k`, which broke in the step being recorded: its position and normal
    /// are the bond's contact point and normal at the start of that step (before its motion pass),
    /// the positions its forces, and so its break, came from.
    fn crack_event(&self, k: usize) -> Crack {
        let b = &self.bonds[k];
        let p = &self.particles;
        let (i, j) = (b.i as usize, b.j as usize);
        let law = self.config.bond.as_ref().expect("bonds break only under a bond law");
        let mode = match bond_failure(&b.load, &b.geometry, &b.strength, law) {
            Some(Failure::Tensile) => CrackMode::Tensile,
            _ => CrackMode::Shear,
        };
        let frame = disk_pair_frame(p.position[i], p.position[j], p.radius[i], p.radius[j]);
        let (normal, arm) = frame.map_or(([1.0, 0.0], p.radius[i]), |f| (f.normal, f.arm_i));
        let position = [p.position[i][0] + arm * normal[0], p.position[i][1] + arm * normal[1]];
        Crack { time: self.time, step: self.steps, position, normal, mode, i: b.i, j: b.j }
    }
}
