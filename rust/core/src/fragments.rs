//! Fragments: the connected components of the graph of intact bonds (physics.md section 5).
//!
//! After a cut, the main body is the component holding the fixed particles and every other
//! component is a chip. Components are found with a union-find over the bonds, and labelled in
//! the order of their smallest particle index, so the labels depend only on the bond graph (not
//! on the order the bonds are listed in, nor on the thread count).

/// Union-find over `n` elements with path halving and union by size.
struct DisjointSets {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl DisjointSets {
    fn new(n: usize) -> Self {
        Self { parent: (0..n as u32).collect(), size: vec![1; n] }
    }

    fn root(&mut self, mut a: u32) -> u32 {
        while self.parent[a as usize] != a {
            let grand = self.parent[self.parent[a as usize] as usize];
            self.parent[a as usize] = grand;
            a = grand;
        }
        a
    }

    fn join(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.root(a), self.root(b));
        if ra == rb {
            return;
        }
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] { (ra, rb) } else { (rb, ra) };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
    }
}

/// Component label of each of `n` particles joined by the `bonds` (index pairs) whose `intact`
/// flag is set: 0 for the component of particle 0, then 1, 2, ... in the order of each
/// component's smallest particle index. A particle with no intact bond is a component of its own.
///
/// Panics if a bond names a particle `>= n` (callers validate their input).
pub fn components(n: usize, bonds: &[[u32; 2]], intact: &[bool]) -> Vec<u32> {
    assert_eq!(bonds.len(), intact.len(), "one intact flag per bond");
    let mut sets = DisjointSets::new(n);
    for (&[i, j], _) in bonds.iter().zip(intact).filter(|(_, &ok)| ok) {
        sets.join(i, j);
    }
    let mut label_of_root = vec![u32::MAX; n];
    let mut next = 0;
    (0..n as u32)
        .map(|i| {
            let r = sets.root(i) as usize;
            if label_of_root[r] == u32::MAX {
                label_of_root[r] = next;
                next += 1;
            }
            label_of_root[r]
        })
        .collect()
}
