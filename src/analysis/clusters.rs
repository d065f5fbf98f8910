//! Connected clusters of disks of one class: two disks of the class are joined when their
//! centres are closer than the cutoff (the q6 neighbour cutoff). How large the ordered regions
//! of a state are, which the fractions alone do not say.

use crate::analysis::order::{DiskOrder, OrderClass};
use crate::engine::neighbors::CellGrid;
use crate::Vec2;

/// The sizes of the clusters of `class`, largest first.
pub fn cluster_sizes(
    positions: &[Vec2],
    orders: &[DiskOrder],
    class: OrderClass,
    cutoff: f64,
) -> Vec<usize> {
    let n = positions.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut pairs = Vec::new();
    CellGrid::default().pairs_within(positions, cutoff, &mut pairs);
    for &(i, j) in &pairs {
        let (i, j) = (i as usize, j as usize);
        if orders[i].class == class && orders[j].class == class {
            let (a, b) = (root(&mut parent, i), root(&mut parent, j));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut sizes = vec![0usize; n];
    for i in (0..n).filter(|&i| orders[i].class == class) {
        let r = root(&mut parent, i);
        sizes[r] += 1;
    }
    let mut sizes: Vec<usize> = sizes.into_iter().filter(|&s| s > 0).collect();
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    sizes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::order::OrderAnalysis;
    use crate::config::Order;

    /// Two hexagonal patches far apart are two clusters; a disordered disk between two
    /// hexagonal ones does not join them.
    #[test]
    fn patches_apart_are_separate_clusters() {
        let mut positions = Vec::new();
        for shift in [0.0, 50.0] {
            for a in -3i32..=3 {
                for b in -3i32..=3 {
                    if (a + b).abs() <= 3 {
                        positions.push(Vec2::new(
                            shift + a as f64 + 0.5 * b as f64,
                            b as f64 * 0.75f64.sqrt(),
                        ));
                    }
                }
            }
        }
        let rule = Order::default();
        let orders = OrderAnalysis::default().analyze(&positions, &rule);
        let sizes = cluster_sizes(&positions, &orders, OrderClass::Hexagonal, rule.cutoff);
        // Each 37-disk hexagon has 19 inner disks with six neighbours.
        assert_eq!(sizes, vec![19, 19]);
    }
}
