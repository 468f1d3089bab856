//! Kernel neighbours: for each particle, the particles whose centres were closer than the support 2h
//! plus a skin at the last build. The list is rebuilt only when a particle moved more than half the
//! skin since. The first pass evaluates the kernel of each neighbour as it goes and leaves the
//! weight of each entry for the gradient pass (a separate pass storing a factor per pair was
//! measured slower).

use crate::csr::pair_ends;
use crate::neighbor::grid::pairs_within;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct KernelPairs {
    /// Smoothing length h, m (support 2h).
    pub h: f64,
    skin: f64,
    /// start[i]..start[i + 1] indexes `neighbours` for particle i.
    start: Vec<u32>,
    /// Each particle's neighbours within 2h + skin at the last build, ascending.
    neighbours: Vec<u32>,
    reference: Vec<[f64; 2]>,
    /// Builds so far in this process (the GPU path uploads the list when it changes).
    #[serde(skip)]
    generation: u64,
    /// Wall-clock time of those builds.
    #[serde(skip)]
    build_time: std::time::Duration,
}

impl KernelPairs {
    /// Kernel pairs of the particles at `x` (m) for smoothing length `h` (m).
    pub fn new(h: f64, x: &[[f64; 2]]) -> Self {
        let mut k = KernelPairs {
            h,
            skin: 0.1 * h,
            start: Vec::new(),
            neighbours: Vec::new(),
            reference: Vec::new(),
            generation: 0,
            build_time: Default::default(),
        };
        k.rebuild(x);
        k
    }

    fn rebuild(&mut self, x: &[[f64; 2]]) {
        let clock = std::time::Instant::now();
        let centres = vec![0.0; x.len()];
        let pairs = pairs_within(x, &centres, 2.0 * self.h + self.skin);
        // Each particle lists the other end of each of its pairs, then in ascending order.
        let ends = |k: usize| (pairs[k][0], pairs[k][1]);
        (self.start, self.neighbours) = pair_ends(x.len(), pairs.len(), ends, |k, side| pairs[k][1 - side as usize]);
        for i in 0..x.len() {
            self.neighbours[self.start[i] as usize..self.start[i + 1] as usize].sort_unstable();
        }
        self.reference = x.to_vec();
        self.generation += 1;
        self.build_time += clock.elapsed();
    }

    /// The lists as built: `start[i]..start[i + 1]` indexes particle i's entries of `neighbours`.
    pub fn lists(&self) -> (&[u32], &[u32]) {
        (&self.start, &self.neighbours)
    }

    /// Which build the lists are (it changes at every rebuild): the builds so far in this process.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Wall-clock time of the builds so far in this process.
    pub fn build_time(&self) -> std::time::Duration {
        self.build_time
    }

    /// Squared displacement of particle `i` at `x` (m) since the last build, m^2.
    #[inline]
    pub fn drift2(&self, i: usize, x: [f64; 2]) -> f64 {
        let r = self.reference[i];
        (x[0] - r[0]).powi(2) + (x[1] - r[1]).powi(2)
    }

    /// Rebuilds the list at `x` if the largest squared drift `max_drift2` (m^2) exceeds half the skin.
    pub fn update(&mut self, x: &[[f64; 2]], max_drift2: f64) {
        if 4.0 * max_drift2 >= self.skin * self.skin {
            self.rebuild(x);
        }
    }

    /// The listed neighbours of particle `i` (some may lie outside the support; the kernel is 0 there).
    #[inline]
    pub fn of(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.neighbours[self.start[i] as usize..self.start[i + 1] as usize].iter().map(|&j| j as usize)
    }
}
