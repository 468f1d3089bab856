//! Uniform cell grid built by count, prefix sum and scatter (as in taichi_dem), and the list of
//! disk pairs closer than a range, used as a Verlet list with a skin.
//!
//! With cells at least 2 R_max + range wide, every pair within range lies in neighbouring cells.
//! Within a cell particles keep ascending index order, and the pair list comes out sorted by (i, j),
//! so the result is the same for any thread count.

use rayon::prelude::*;

use crate::csr::group_by_key;

/// Particles per parallel work item in neighbour searches.
const CHUNK: usize = 512;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct CellGrid {
    origin: [f64; 2],
    cell_size: f64,
    nx: usize,
    ny: usize,
    /// cell_start[c]..cell_start[c + 1] indexes `members` for cell c.
    cell_start: Vec<u32>,
    /// Particle indices grouped by cell, ascending within a cell.
    members: Vec<u32>,
}

impl CellGrid {
    /// Grid over the bounding box of `positions` with cells of at least `min_cell_size` (m). The cell
    /// count is capped near the particle count, so a far-flung fragment makes cells larger, never
    /// the grid huge.
    pub fn build(positions: &[[f64; 2]], min_cell_size: f64) -> Self {
        let (lo, hi) = bounding_box(positions);
        let span = [hi[0] - lo[0], hi[1] - lo[1]];
        let max_cells = (4 * positions.len()).max(64) as f64;
        let mut cell_size = min_cell_size;
        while (span[0] / cell_size + 1.0) * (span[1] / cell_size + 1.0) > max_cells {
            cell_size *= 2.0;
        }
        let nx = (span[0] / cell_size) as usize + 1;
        let ny = (span[1] / cell_size) as usize + 1;
        let mut grid = CellGrid { origin: lo, cell_size, nx, ny, cell_start: Vec::new(), members: Vec::new() };
        let cells: Vec<u32> = positions.par_iter().map(|x| grid.cell_index(*x) as u32).collect();
        (grid.cell_start, grid.members) = group_by_key(nx * ny, || cells.iter().enumerate().map(|(k, &c)| (c, k as u32)));
        grid
    }

    fn cell_coords(&self, x: [f64; 2]) -> (usize, usize) {
        let cx = ((x[0] - self.origin[0]) / self.cell_size).max(0.0) as usize;
        let cy = ((x[1] - self.origin[1]) / self.cell_size).max(0.0) as usize;
        (cx.min(self.nx - 1), cy.min(self.ny - 1))
    }

    fn cell_index(&self, x: [f64; 2]) -> usize {
        let (cx, cy) = self.cell_coords(x);
        cy * self.nx + cx
    }

    /// Calls `f(j)` for every particle in the 3 x 3 block of cells around `x`.
    #[inline]
    pub fn for_each_near(&self, x: [f64; 2], mut f: impl FnMut(usize)) {
        let (cx, cy) = self.cell_coords(x);
        for gy in cy.saturating_sub(1)..(cy + 2).min(self.ny) {
            let row = gy * self.nx;
            let (a, b) = (row + cx.saturating_sub(1), row + (cx + 2).min(self.nx));
            for &j in &self.members[self.cell_start[a] as usize..self.cell_start[b] as usize] {
                f(j as usize);
            }
        }
    }
}

/// Smallest and largest coordinates of a set of points.
pub fn bounding_box(positions: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    positions.iter().fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), x| {
        ([lo[0].min(x[0]), lo[1].min(x[1])], [hi[0].max(x[0]), hi[1].max(x[1])])
    })
}

/// True when disks i and j have a surface gap below `range` (m).
#[inline]
fn within(positions: &[[f64; 2]], radii: &[f64], i: usize, j: usize, range: f64) -> bool {
    let d = [positions[j][0] - positions[i][0], positions[j][1] - positions[i][1]];
    let reach = radii[i] + radii[j] + range;
    d[0] * d[0] + d[1] * d[1] < reach * reach
}

/// Every pair i < j whose surface gap is below `range` (m), sorted by (i, j).
pub fn pairs_within(positions: &[[f64; 2]], radii: &[f64], range: f64) -> Vec<[u32; 2]> {
    if positions.is_empty() {
        return Vec::new();
    }
    let r_max = radii.iter().cloned().fold(0.0, f64::max);
    let grid = CellGrid::build(positions, 2.0 * r_max + range);
    let chunks: Vec<Vec<[u32; 2]>> = (0..positions.len())
        .into_par_iter()
        .step_by(CHUNK)
        .map(|start| {
            let mut out = Vec::new();
            for i in start..(start + CHUNK).min(positions.len()) {
                let first = out.len();
                grid.for_each_near(positions[i], |j| {
                    if j > i && within(positions, radii, i, j, range) {
                        out.push([i as u32, j as u32]);
                    }
                });
                out[first..].sort_unstable();
            }
            out
        })
        .collect();
    chunks.concat()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same list by testing every pair: the slow reference the grid is tested against.
    fn pairs_within_brute_force(positions: &[[f64; 2]], radii: &[f64], range: f64) -> Vec<[u32; 2]> {
        let n = positions.len();
        (0..n).flat_map(|i| (i + 1..n).filter(move |&j| within(positions, radii, i, j, range)).map(move |j| [i as u32, j as u32])).collect()
    }

    /// A small deterministic generator so the core needs no random-number crate.
    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn grid_equals_brute_force_on_random_packings() {
        for (seed, n, box_size) in [(1u64, 500, 0.02), (7, 2000, 0.05), (42, 300, 1.0)] {
            let mut s = seed;
            let x: Vec<[f64; 2]> = (0..n).map(|_| [lcg(&mut s) * box_size, lcg(&mut s) * box_size * 0.5]).collect();
            let r: Vec<f64> = (0..n).map(|_| 0.5e-3 + 0.25e-3 * lcg(&mut s)).collect();
            for range in [0.0, 1e-4, 1e-3] {
                assert_eq!(pairs_within(&x, &r, range), pairs_within_brute_force(&x, &r, range));
            }
        }
    }

    #[test]
    fn a_far_fragment_caps_the_cell_count() {
        let mut x: Vec<[f64; 2]> = (0..100).map(|k| [(k % 10) as f64 * 1e-3, (k / 10) as f64 * 1e-3]).collect();
        x.push([1e3, 1e3]);
        let r = vec![0.5e-3; x.len()];
        let grid = CellGrid::build(&x, 2e-3);
        assert!(grid.nx * grid.ny <= 4 * x.len());
        assert_eq!(pairs_within(&x, &r, 1e-4), pairs_within_brute_force(&x, &r, 1e-4));
    }
}
