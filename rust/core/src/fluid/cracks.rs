//! Which cracks the sea has reached (`PoreFluid::crack_drainage`; physics.md section 2, "Cracks
//! open to the sea"; docs/decisions.md, "A crack inside the rock is not free surface").
//!
//! A bond's crack opens by a fraction of a grain: the free-surface rule, which reads the kernel
//! support's emptiness, sees almost none of it, so a crack through the cut zone stays as undrained
//! as the rock around it. The water outside fills a crack that reaches it, though, at its
//! pressure. Here a crack is the pair of grains of a broken bond; cracks that share a grain are
//! one network (a crack path between two rows of grains breaks bonds that pairwise share one); a
//! network with a grain on the free surface is wet from then on (cracks do not heal), and all its
//! grains are held at the ambient pressure as free-surface grains are. A network sealed inside the
//! rock keeps its pore pressure. The free surface is the one found at the last fluid update, so a
//! network that reaches the surface drains from the next update on.

/// The crack networks of a specimen, as a union-find over its grains.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct CrackNetwork {
    /// The union-find parent of each grain (a root is its own); empty when cracks do not drain.
    parent: Vec<u32>,
    /// Per root: its network reaches the free surface.
    wet: Vec<bool>,
    /// The grains with a broken bond not yet drained, in the order they first cracked (a drained
    /// one leaves: its root stays wet, and `soak` need not visit it again), and per grain whether
    /// it has a broken bond.
    open: Vec<u32>,
    cracked: Vec<bool>,
    /// Per grain: held at the ambient pressure, its network being wet.
    drained: Vec<bool>,
    /// Bumped whenever `drained` grows, and the grains that last grew it: the GPU uploads them.
    generation: u64,
    #[serde(skip)]
    fresh: Vec<u32>,
}

impl CrackNetwork {
    /// The networks of `n` grains before any crack; `tracked` false keeps none (cracks do not
    /// drain) and costs nothing.
    pub fn new(n: usize, tracked: bool) -> Self {
        let n = if tracked { n } else { 0 };
        CrackNetwork {
            parent: (0..n as u32).collect(),
            wet: vec![false; n],
            open: Vec::new(),
            cracked: vec![false; n],
            drained: vec![false; n],
            generation: 0,
            fresh: Vec::new(),
        }
    }

    /// Adds the crack of the broken bond between grains `i` and `j`.
    pub fn crack(&mut self, i: u32, j: u32) {
        if self.parent.is_empty() {
            return;
        }
        for g in [i, j] {
            if !std::mem::replace(&mut self.cracked[g as usize], true) {
                self.open.push(g);
            }
        }
        let (a, b) = (self.root(i), self.root(j));
        if a != b {
            // The larger index heads: any rule does, this one needs no sizes.
            let (head, other) = if a > b { (a, b) } else { (b, a) };
            self.parent[other as usize] = head;
            self.wet[head as usize] |= self.wet[other as usize];
        }
    }

    /// Marks wet every network with a grain flagged in `surface` (the free surface, one flag per
    /// grain) and drains its grains.
    pub fn soak(&mut self, surface: &[bool]) {
        for k in 0..self.open.len() {
            let g = self.open[k];
            if surface[g as usize] {
                let r = self.root(g);
                self.wet[r as usize] = true;
            }
        }
        self.fresh.clear();
        for k in 0..self.open.len() {
            let g = self.open[k];
            let root = self.root(g);
            if !self.drained[g as usize] && self.wet[root as usize] {
                self.drained[g as usize] = true;
                self.fresh.push(g);
            }
        }
        if !self.fresh.is_empty() {
            let drained = &self.drained;
            self.open.retain(|&g| !drained[g as usize]);
            self.generation += 1;
        }
    }

    /// Whether grain `i` is held at the ambient pressure.
    #[inline]
    pub fn drained(&self, i: usize) -> bool {
        self.drained.get(i).copied().unwrap_or(false)
    }

    /// How many grains are.
    pub fn drained_count(&self) -> usize {
        self.drained.iter().filter(|&&d| d).count()
    }

    /// Changes whenever the drained grains do.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The grains the last `soak` drained, which took `generation` to its value (after a
    /// checkpoint is loaded, none).
    pub fn fresh(&self) -> &[u32] {
        &self.fresh
    }

    /// The root of `g`'s network, halving the path on the way.
    fn root(&mut self, mut g: u32) -> u32 {
        while self.parent[g as usize] != g {
            let up = self.parent[self.parent[g as usize] as usize];
            self.parent[g as usize] = up;
            g = up;
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::CrackNetwork;

    fn drained(net: &CrackNetwork, n: usize) -> Vec<usize> {
        (0..n).filter(|&g| net.drained(g)).collect()
    }

    #[test]
    fn a_network_drains_once_one_of_its_grains_is_on_the_surface_and_merges_carry_it() {
        let mut net = CrackNetwork::new(10, true);
        let mut surface = vec![false; 10];
        // Two networks: 0-1-2 (grain 0 on the surface) and 5-6 sealed inside.
        for (i, j) in [(1, 2), (0, 1), (5, 6)] {
            net.crack(i, j);
        }
        net.soak(&surface);
        assert!(drained(&net, 10).is_empty(), "nothing is wet before a grain of a network is on the surface");
        surface[0] = true;
        net.soak(&surface);
        assert_eq!(drained(&net, 10), [0, 1, 2]);
        let generation = net.generation();
        // Off the surface again (a chip moved on), the network stays wet: cracks do not heal.
        surface[0] = false;
        net.soak(&surface);
        assert_eq!((drained(&net, 10), net.generation()), (vec![0, 1, 2], generation));
        // A crack joining the sealed network to the wet one drains it.
        net.crack(6, 2);
        net.soak(&surface);
        assert_eq!(drained(&net, 10), [0, 1, 2, 5, 6]);
        assert!(net.generation() > generation);
        assert_eq!(net.fresh(), [5, 6]);
        assert_eq!(net.drained_count(), 5);
    }

    #[test]
    fn untracked_cracks_never_drain() {
        let mut net = CrackNetwork::new(4, false);
        net.crack(0, 1);
        net.soak(&[true; 4]);
        assert_eq!((net.drained_count(), net.generation()), (0, 0));
    }
}
