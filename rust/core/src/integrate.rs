//! Stage 4 of a step: PFC local damping and the centred-difference (leapfrog) update
//! (physics.md section 1, "Damping" and "Integration").
//!
//! v(n+1/2) = v(n-1/2) + dt (F(n) + F_d)/m and x(n+1) = x(n) + dt v(n+1/2), per degree of freedom
//! x, y, theta. Fixed particles keep their prescribed velocity. The kinetic energy at step n is the
//! leapfrog's own 1/2 m v(n-1/2) v(n+1/2), which a linear system conserves exactly.

use rayon::prelude::*;

use crate::state::Particles;

/// Particles per parallel work item; fixed, so chunked sums are the same on any thread count.
const CHUNK: usize = 1024;

/// PFC local damping force on one degree of freedom: F_d = -alpha |F| sign(v).
#[inline]
pub fn local_damping(force: f64, velocity: f64, alpha: f64) -> f64 {
    if velocity == 0.0 {
        0.0
    } else {
        -alpha * force.abs() * velocity.signum()
    }
}

/// One degree of freedom over one step: (new velocity, work dissipated by damping, kinetic energy).
/// The damping work is -F_d times the mean of the two half-step velocities, times dt.
#[inline]
pub fn leapfrog(velocity: f64, force: f64, mass: f64, alpha: f64, dt: f64) -> (f64, f64, f64) {
    let damping = local_damping(force, velocity, alpha);
    let next = velocity + dt * (force + damping) / mass;
    (next, -damping * 0.5 * (velocity + next) * dt, 0.5 * mass * velocity * next)
}

/// What the motion stage sums over the particles.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MotionTally {
    /// Kinetic energy at this step, J/m.
    pub kinetic: f64,
    /// Energy dissipated by local damping in this step, J/m.
    pub damping: f64,
    /// Work done in this step on the assembly by fixed particles moving with prescribed velocity, J/m.
    pub boundary_work: f64,
    /// Work done in this step by the pore-pressure coupling force, J/m.
    pub fluid_work: f64,
    /// Largest squared displacement from the neighbour-list reference positions, m^2.
    pub max_drift2: f64,
    /// The lowest-index particle whose motion is not physical, and why.
    pub diverged: Option<(usize, &'static str)>,
}

impl MotionTally {
    fn then(self, o: MotionTally) -> MotionTally {
        MotionTally {
            kinetic: self.kinetic + o.kinetic,
            damping: self.damping + o.damping,
            boundary_work: self.boundary_work + o.boundary_work,
            fluid_work: self.fluid_work + o.fluid_work,
            max_drift2: self.max_drift2.max(o.max_drift2),
            diverged: self.diverged.or(o.diverged),
        }
    }
}

/// Why particle motion is not physical: a non-finite state, or a jump of more than its own radius in
/// one step (an explicit DEM step moves a disk by a small fraction of it).
#[inline]
fn divergence(x: [f64; 2], v: [f64; 2], w: f64, radius: f64, dt: f64) -> Option<&'static str> {
    if !(x[0].is_finite() && x[1].is_finite() && v[0].is_finite() && v[1].is_finite() && w.is_finite()) {
        Some("its position or velocity is not a finite number")
    } else if (v[0] * v[0] + v[1] * v[1]) * dt * dt > radius * radius {
        Some("it moved more than its radius in one step")
    } else {
        None
    }
}

/// Advances every particle by one step from the forces in `p.force` and `p.torque`. `reference` are
/// the positions at the last neighbour-list build; `fluid_force` (N/m, empty when dry) is the part of
/// the forces that the pore fluid exerts, whose work is tallied.
pub fn motion_pass(p: &mut Particles, reference: &[[f64; 2]], fluid_force: &[[f64; 2]], alpha: f64, dt: f64) -> MotionTally {
    let Particles { position, velocity, rotation, angular_velocity, radius, mass, inertia, fixed, force, torque } = p;
    let partial: Vec<MotionTally> = (
        position.par_chunks_mut(CHUNK),
        velocity.par_chunks_mut(CHUNK),
        rotation.par_chunks_mut(CHUNK),
        angular_velocity.par_chunks_mut(CHUNK),
    )
        .into_par_iter()
        .enumerate()
        .map(|(c, (x, v, theta, w))| {
            let mut tally = MotionTally::default();
            for k in 0..x.len() {
                let q = c * CHUNK + k;
                let (f, t, m, i) = (force[q], torque[q], mass[q], inertia[q]);
                if fixed[q] {
                    tally.kinetic += 0.5 * m * (v[k][0] * v[k][0] + v[k][1] * v[k][1]) + 0.5 * i * w[k] * w[k];
                    tally.boundary_work -= (f[0] * v[k][0] + f[1] * v[k][1] + t * w[k]) * dt;
                } else {
                    for d in 0..2 {
                        let (next, lost, kinetic) = leapfrog(v[k][d], f[d], m, alpha, dt);
                        if let Some(ff) = fluid_force.get(q) {
                            tally.fluid_work += ff[d] * 0.5 * (v[k][d] + next) * dt;
                        }
                        v[k][d] = next;
                        tally.damping += lost;
                        tally.kinetic += kinetic;
                    }
                    let (next, lost, kinetic) = leapfrog(w[k], t, i, alpha, dt);
                    w[k] = next;
                    tally.damping += lost;
                    tally.kinetic += kinetic;
                }
                x[k][0] += dt * v[k][0];
                x[k][1] += dt * v[k][1];
                theta[k] += dt * w[k];
                if tally.diverged.is_none() {
                    tally.diverged = divergence(x[k], v[k], w[k], radius[q], dt).map(|why| (q, why));
                }
                let drift = [x[k][0] - reference[q][0], x[k][1] - reference[q][1]];
                tally.max_drift2 = tally.max_drift2.max(drift[0] * drift[0] + drift[1] * drift[1]);
            }
            tally
        })
        .collect();
    partial.into_iter().fold(MotionTally::default(), MotionTally::then)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damping_opposes_velocity_with_a_fraction_of_the_force() {
        assert_eq!(local_damping(10.0, 2.0, 0.7), -7.0);
        assert_eq!(local_damping(-10.0, -2.0, 0.7), 7.0);
        assert_eq!(local_damping(10.0, 0.0, 0.7), 0.0);
    }

    #[test]
    fn leapfrog_conserves_its_energy_on_a_linear_spring() {
        // x'' = -k x: the discrete energy 1/2 m v- v+ + 1/2 k x^2 is an exact invariant.
        let (m, k, dt) = (2.0, 50.0, 0.1);
        let (mut x, mut v) = (1.0, 0.0);
        let mut first = None;
        for _ in 0..1000 {
            let (next, lost, kinetic) = leapfrog(v, -k * x, m, 0.0, dt);
            let energy = kinetic + 0.5 * k * x * x;
            assert_eq!(lost, 0.0);
            let e0 = *first.get_or_insert(energy);
            assert!((energy - e0).abs() < 1e-12 * e0);
            v = next;
            x += dt * v;
        }
    }
}
