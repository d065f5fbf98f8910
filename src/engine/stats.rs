//! What one step did: contacts, sliding, bridges and wall contacts, with the events of the
//! step (contacts made and broken, bridges formed and ruptured) and the extremes the health
//! check reads.

use serde::{Deserialize, Serialize};

/// Counters of the last force evaluation. States (`contacts`, `sliding`, …) are those after
/// the step; events (`contacts_made`, …) compare the pair histories before and after it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StepStats {
    /// Disk pairs in contact (`δ > 0`).
    pub contacts: usize,
    /// Pairs in contact now that were not at the previous step.
    pub contacts_made: usize,
    /// Pairs in contact at the previous step that are not now.
    pub contacts_broken: usize,
    /// Disk pairs whose tangential force is at the Coulomb limit.
    pub sliding: usize,
    /// Disks touching the wall.
    pub wall_contacts: usize,
    /// Wall contacts at the Coulomb limit.
    pub wall_sliding: usize,
    /// Live capillary bridges.
    pub bridges: usize,
    /// Bridges that formed at this step.
    pub bridges_formed: usize,
    /// Bridges that ruptured at this step.
    pub bridges_ruptured: usize,
    /// Largest pair overlap, in units of the contact's diameter.
    pub max_pair_overlap: f64,
    /// Largest wall overlap, in units of the disk's diameter.
    pub max_wall_overlap: f64,
    /// Disks whose centre lies outside the container.
    pub outside: usize,
}

/// Events summed over several steps (between two samples of a run), beside the states of
/// the last of them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StepEvents {
    pub contacts_made: u64,
    pub contacts_broken: u64,
    pub bridges_formed: u64,
    pub bridges_ruptured: u64,
}

impl StepEvents {
    /// Add one step's events.
    pub fn add(&mut self, s: &StepStats) {
        self.contacts_made += s.contacts_made as u64;
        self.contacts_broken += s.contacts_broken as u64;
        self.bridges_formed += s.bridges_formed as u64;
        self.bridges_ruptured += s.bridges_ruptured as u64;
    }
}
