//! Compressed per-key lists (CSR) by counting sort: the cell grid's particles by cell, and each
//! particle's pairs (the load sums of gather.rs) or neighbours (the fluid's kernel lists).

/// Items grouped by key: `start[k]..start[k + 1]` indexes key k's members in `members`, in the
/// order `items` yields them. `items()` yields (key, member) pairs, the same each time (it is
/// walked twice: to count, then to scatter); every key is below `keys`.
pub fn group_by_key<I: Iterator<Item = (u32, u32)>>(keys: usize, items: impl Fn() -> I) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; keys + 1];
    for (key, _) in items() {
        start[key as usize + 1] += 1;
    }
    for k in 0..keys {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut members = vec![0u32; start[keys] as usize];
    for (key, member) in items() {
        members[fill[key as usize] as usize] = member;
        fill[key as usize] += 1;
    }
    (start, members)
}

/// Both ends of `pairs` pairs, `ends(k) = (i, j)`, grouped by particle (`n` of them): pair k puts
/// `entry(k, 0)` in i's list, then `entry(k, 1)` in j's, so each list is in pair order.
pub fn pair_ends(n: usize, pairs: usize, ends: impl Fn(usize) -> (u32, u32), entry: impl Fn(usize, u32) -> u32) -> (Vec<u32>, Vec<u32>) {
    group_by_key(n, || {
        (0..pairs).flat_map(|k| {
            let (i, j) = ends(k);
            [(i, entry(k, 0)), (j, entry(k, 1))]
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_are_grouped_by_key_in_the_order_given() {
        let items = [(2, 10), (0, 11), (2, 12), (1, 13), (0, 14)];
        let (start, members) = group_by_key(4, || items.iter().copied());
        assert_eq!(start, [0, 2, 3, 5, 5]);
        assert_eq!(members, [11, 14, 13, 10, 12]);
    }

    #[test]
    fn each_particle_lists_its_pairs_ends_in_pair_order() {
        let pairs = [[0u32, 2], [1, 2], [0, 1]];
        let (start, entries) = pair_ends(3, pairs.len(), |k| (pairs[k][0], pairs[k][1]), |k, side| (k as u32) << 1 | side);
        assert_eq!(start, [0, 2, 4, 6]);
        assert_eq!(entries, [0, 2 << 1, 1 << 1, 2 << 1 | 1, 1, 1 << 1 | 1]);
    }
}
