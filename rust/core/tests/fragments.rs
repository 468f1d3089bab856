//! Fragments are the connected components of the intact-bond graph, on hand-built graphs.

use smsdem_core::fragments::components;

#[test]
fn a_chain_is_one_component_until_a_bond_breaks() {
    let bonds = [[0, 1], [1, 2], [2, 3], [3, 4]];
    assert_eq!(components(5, &bonds, &[true; 4]), vec![0; 5]);
    // Breaking the middle bond splits the chain in two.
    assert_eq!(components(5, &bonds, &[true, true, false, true]), vec![0, 0, 0, 1, 1]);
}

#[test]
fn labels_follow_the_smallest_particle_of_each_component() {
    // Two triangles {0, 3, 5} and {1, 2, 4}, listed interleaved, and a loner 6.
    let bonds = [[4, 2], [3, 0], [1, 4], [5, 3], [2, 1], [0, 5]];
    let labels = components(7, &bonds, &[true; 6]);
    assert_eq!(labels, vec![0, 1, 1, 0, 1, 0, 2]);
    // The bond order does not change the labels.
    let mut reversed = bonds;
    reversed.reverse();
    assert_eq!(components(7, &reversed, &[true; 6]), labels);
}

#[test]
fn particles_whose_bonds_all_broke_are_single_chips() {
    let bonds = [[0, 1], [0, 2], [1, 2], [2, 3]];
    let labels = components(4, &bonds, &[false, false, true, false]);
    assert_eq!(labels, vec![0, 1, 1, 2]);
}

#[test]
fn a_large_random_graph_matches_a_breadth_first_search() {
    // A 60 x 60 square lattice with about 56 % of its bonds broken by a fixed hash, above the
    // bond-percolation threshold (50 %), so it falls apart into many pieces: union-find must
    // agree with a plain breadth-first search on the same graph.
    let side = 60u32;
    let id = |r: u32, c: u32| r * side + c;
    let mut bonds = Vec::new();
    for r in 0..side {
        for c in 0..side {
            if c + 1 < side {
                bonds.push([id(r, c), id(r, c + 1)]);
            }
            if r + 1 < side {
                bonds.push([id(r, c), id(r + 1, c)]);
            }
        }
    }
    let intact: Vec<bool> = (0..bonds.len() as u64).map(|k| (k.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 60) >= 9).collect();
    let n = (side * side) as usize;
    let labels = components(n, &bonds, &intact);

    let mut adjacency = vec![Vec::new(); n];
    for (&[i, j], _) in bonds.iter().zip(&intact).filter(|(_, &ok)| ok) {
        adjacency[i as usize].push(j as usize);
        adjacency[j as usize].push(i as usize);
    }
    let mut bfs = vec![u32::MAX; n];
    let mut next = 0;
    for start in 0..n {
        if bfs[start] != u32::MAX {
            continue;
        }
        let mut queue = std::collections::VecDeque::from([start]);
        bfs[start] = next;
        while let Some(a) = queue.pop_front() {
            for &b in &adjacency[a] {
                if bfs[b] == u32::MAX {
                    bfs[b] = next;
                    queue.push_back(b);
                }
            }
        }
        next += 1;
    }
    assert_eq!(labels, bfs);
    assert!(next > 100, "the broken pattern must split the lattice, got {next} pieces");
}
