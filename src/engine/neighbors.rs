//! Neighbour search: a cell grid that lists every pair closer than a cutoff, and a Verlet
//! list with a skin that decides when that search must be repeated.

use crate::Vec2;

/// Reusable buffers of the cell grid.
#[derive(Debug, Default, Clone)]
pub struct CellGrid {
    cell_start: Vec<u32>,
    cell_disks: Vec<u32>,
    disk_cell: Vec<u32>,
    cell_fill: Vec<u32>,
}

impl CellGrid {
    /// Every pair `(lo, hi)`, `lo < hi`, with centre distance `< cutoff`, sorted by key, into
    /// `out`. Exact (not approximate): the grid only prunes, the distance decides. Positions
    /// that are not finite never pair.
    pub fn pairs_within(&mut self, positions: &[Vec2], cutoff: f64, out: &mut Vec<(u32, u32)>) {
        out.clear();
        let n = positions.len();
        let finite = |p: &Vec2| p.x.is_finite() && p.y.is_finite();
        let (mut min, mut max) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
        for p in positions.iter().filter(|p| finite(p)) {
            min = min.inf(p);
            max = max.sup(p);
        }
        // No finite position at all leaves min > max.
        if n < 2 || min.x > max.x {
            return;
        }
        // At most about 2N cells; a cell is never smaller than the cutoff.
        let max_cells_per_side = ((2 * n) as f64).sqrt().ceil().max(1.0);
        let extent = max - min;
        let cell = cutoff
            .max(extent.x / max_cells_per_side)
            .max(extent.y / max_cells_per_side)
            .max(f64::MIN_POSITIVE);
        let nx = ((extent.x / cell) as usize + 1).min(max_cells_per_side as usize + 1);
        let ny = ((extent.y / cell) as usize + 1).min(max_cells_per_side as usize + 1);
        let cell_of = |p: &Vec2| -> (usize, usize) {
            let cx = (((p.x - min.x) / cell) as usize).min(nx - 1);
            let cy = (((p.y - min.y) / cell) as usize).min(ny - 1);
            (cx, cy)
        };

        // Counting sort of the disks by cell, stable in disk index.
        self.cell_start.clear();
        self.cell_start.resize(nx * ny + 1, 0);
        self.disk_cell.clear();
        for p in positions {
            let c = if finite(p) {
                let (cx, cy) = cell_of(p);
                (cy * nx + cx) as u32
            } else {
                u32::MAX
            };
            self.disk_cell.push(c);
            if c != u32::MAX {
                self.cell_start[c as usize + 1] += 1;
            }
        }
        for c in 0..nx * ny {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_disks.clear();
        self.cell_disks.resize(self.cell_start[nx * ny] as usize, 0);
        self.cell_fill.clear();
        self.cell_fill.extend_from_slice(&self.cell_start);
        for (i, &c) in self.disk_cell.iter().enumerate() {
            if c != u32::MAX {
                self.cell_disks[self.cell_fill[c as usize] as usize] = i as u32;
                self.cell_fill[c as usize] += 1;
            }
        }

        let cutoff_sq = cutoff * cutoff;
        let members = |c: usize| {
            &self.cell_disks[self.cell_start[c] as usize..self.cell_start[c + 1] as usize]
        };
        for cy in 0..ny {
            for cx in 0..nx {
                let here = members(cy * nx + cx);
                for (a, &i) in here.iter().enumerate() {
                    for &j in &here[a + 1..] {
                        push_if_close(positions, i, j, cutoff_sq, out);
                    }
                }
                // Half stencil: east, north-west, north, north-east.
                for (dx, dy) in [(1isize, 0isize), (-1, 1), (0, 1), (1, 1)] {
                    let (ox, oy) = (cx as isize + dx, cy as isize + dy);
                    if ox < 0 || oy < 0 || ox >= nx as isize || oy >= ny as isize {
                        continue;
                    }
                    let there = members(oy as usize * nx + ox as usize);
                    for &i in here {
                        for &j in there {
                            push_if_close(positions, i, j, cutoff_sq, out);
                        }
                    }
                }
            }
        }
        out.sort_unstable();
    }
}

#[inline]
fn push_if_close(positions: &[Vec2], i: u32, j: u32, cutoff_sq: f64, out: &mut Vec<(u32, u32)>) {
    if (positions[i as usize] - positions[j as usize]).norm_squared() < cutoff_sq {
        out.push((i.min(j), i.max(j)));
    }
}

/// Every pair closer than `cutoff` by checking all of them: the reference for the grid.
pub fn pairs_within_brute_force(positions: &[Vec2], cutoff: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            if (positions[i] - positions[j]).norm_squared() < cutoff * cutoff {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

/// When to rebuild the candidate list. The list holds every pair closer than
/// `range + skin`; while no disk has moved more than `skin/2` since the build, every pair
/// within `range` is in it.
#[derive(Debug, Clone)]
pub struct VerletList {
    pub range: f64,
    pub skin: f64,
    reference: Vec<Vec2>,
    pub rebuilds: u64,
}

impl VerletList {
    pub fn new(range: f64, skin: f64) -> VerletList {
        VerletList {
            range,
            skin,
            reference: Vec::new(),
            rebuilds: 0,
        }
    }

    /// The cutoff of the candidate search.
    pub fn list_cutoff(&self) -> f64 {
        self.range + self.skin
    }

    /// Some disk moved more than half the skin since the last build (or there was none).
    pub fn needs_rebuild(&self, positions: &[Vec2]) -> bool {
        if self.reference.len() != positions.len() {
            return true;
        }
        let limit_sq = 0.25 * self.skin * self.skin;
        // Every disk is tested (no early exit), so that the loop vectorises; a NaN
        // displacement counts as moved.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        positions
            .iter()
            .zip(&self.reference)
            .fold(false, |moved, (p, r)| {
                moved | !((p - r).norm_squared() <= limit_sq)
            })
    }

    /// The positions the list was built from.
    pub fn reference(&self) -> &[Vec2] {
        &self.reference
    }

    /// Restore the state of a list saved with [`VerletList::reference`] (checkpoints).
    pub fn restore(&mut self, reference: Vec<Vec2>, rebuilds: u64) {
        self.reference = reference;
        self.rebuilds = rebuilds;
    }

    /// Record the positions the list was built from.
    pub fn mark_built(&mut self, positions: &[Vec2]) {
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.rebuilds += 1;
    }
}
