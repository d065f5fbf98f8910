//! Per-pair contact history, keyed by the ordered pair `(lo, hi)` and kept across
//! neighbour-list rebuilds.
//!
//! The entries are the Verlet list itself: every pair within list range, sorted by key, each
//! with its history, so the force loop reads history without a lookup. A rebuild merges the
//! old histories into the new sorted list; a pair that still holds history (a contact or a
//! bridge) is always within range of the new list, and losing one is reported.

use crate::engine::contact::PairHistory;
use serde::{Deserialize, Serialize};

/// One candidate pair, `lo < hi`, with its history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairEntry {
    pub lo: u32,
    pub hi: u32,
    pub history: PairHistory,
}

/// Candidate pairs sorted by `(lo, hi)` with their history.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PairHistories {
    pub entries: Vec<PairEntry>,
}

impl PairHistories {
    /// Replace the candidate pairs by `pairs` (sorted, `lo < hi`), carrying over the history
    /// of every pair present in both. Returns how many pairs with history were dropped
    /// (zero unless the new list misses a live contact or bridge).
    pub fn rebuild(&mut self, pairs: &[(u32, u32)], scratch: &mut Vec<PairEntry>) -> usize {
        scratch.clear();
        scratch.reserve(pairs.len());
        let mut old = self.entries.iter().peekable();
        let mut dropped = 0;
        for &(lo, hi) in pairs {
            let mut history = PairHistory::default();
            while let Some(entry) = old.peek() {
                match (entry.lo, entry.hi).cmp(&(lo, hi)) {
                    std::cmp::Ordering::Less => {
                        dropped += usize::from(!entry.history.is_empty());
                        old.next();
                    }
                    std::cmp::Ordering::Equal => {
                        history = entry.history;
                        old.next();
                        break;
                    }
                    std::cmp::Ordering::Greater => break,
                }
            }
            scratch.push(PairEntry { lo, hi, history });
        }
        dropped += old.filter(|e| !e.history.is_empty()).count();
        std::mem::swap(&mut self.entries, scratch);
        dropped
    }

    /// The entries that carry history (contacts with shear, bridges), in key order.
    pub fn active(&self) -> impl Iterator<Item = &PairEntry> {
        self.entries.iter().filter(|e| !e.history.is_empty())
    }

    /// Number of live capillary bridges.
    pub fn bridges(&self) -> usize {
        self.entries.iter().filter(|e| e.history.bridge).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_shear(lo: u32, hi: u32, s: f64) -> PairEntry {
        PairEntry {
            lo,
            hi,
            history: PairHistory {
                shear_displacement: s,
                bridge: false,
                contact: false,
            },
        }
    }

    #[test]
    fn rebuild_keeps_history_of_pairs_in_both_lists_and_counts_lost_ones() {
        let mut h = PairHistories {
            entries: vec![
                with_shear(0, 1, 1.0),
                with_shear(0, 2, 0.0),
                with_shear(1, 3, 2.0),
            ],
        };
        let mut scratch = Vec::new();
        let dropped = h.rebuild(&[(0, 1), (0, 3), (2, 3)], &mut scratch);
        assert_eq!(
            dropped, 1,
            "(1,3) carried history and is not in the new list"
        );
        assert_eq!(h.entries[0].history.shear_displacement, 1.0);
        assert!(h.entries[1].history.is_empty());
        assert_eq!(h.entries.len(), 3);
    }
}
