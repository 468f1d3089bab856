//! Free-surface detection (physics.md section 2, "Boundary particles"; the paper's Sec. 3.3).
//!
//! Boundary particles are held at the ambient pressure. Unlike the paper (and physics.md), they do
//! carry the coupling force of the gradient to their interior neighbours: with no force on them, a
//! suction inside pulls the second layer away from the surface layer and the ambient water's
//! confinement never reaches the surface, so every new crack face spalls; in the cutting case that
//! made the fluid do tens of times more work on the rock than the tool did
//! (benchmarks/RESULTS.md, "Free-surface particles and the fluid's work", and
//! `a_suction_inside_confines_the_surface_layer` in rust/core/tests/fluid_physics.rs). The paper's rule is
//! `PoreFluid::boundary_force = false`. The default detection rule
//! is the position divergence div r_i = -sum_j V_j |x_ij| dW/dr, about 2 inside (the divergence of x
//! in 2D) and lower where the kernel support is cut by a free surface. The paper's rule counts the
//! neighbours inside the support against the typical count.

/// How free-surface particles are found.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum BoundaryRule {
    /// Boundary where the position divergence is below `threshold` (physics.md: 1.5).
    Divergence { threshold: f64 },
    /// Boundary where fewer than `fraction` (the paper: 0.75) times the typical neighbour count lie
    /// inside the support.
    NeighbourCount { fraction: f64 },
}

/// Whether a particle with position divergence `divergence` and `neighbours` kernel neighbours is on
/// the free surface; `typical` is the median neighbour count of the specimen at creation.
#[inline]
pub fn is_boundary(rule: BoundaryRule, divergence: f64, neighbours: u32, typical: f64) -> bool {
    match rule {
        BoundaryRule::Divergence { threshold } => divergence < threshold,
        BoundaryRule::NeighbourCount { fraction } => (neighbours as f64) < fraction * typical,
    }
}
