//! A checksum of the state's bits, to show determinism.
//!
//! SHA-256 over this byte stream, all integers and floats little-endian, floats as their
//! IEEE-754 bit patterns (`f64::to_bits`):
//! 1. the ASCII tag `swirl-state-v1`;
//! 2. `N` and the step counter, as u64;
//! 3. per disk in index order: x, y, v_x, v_y, ω, wall shear displacement ξ_w (f64 each);
//! 4. per pair that carries history (shear displacement ≠ 0 or a bridge), in key order:
//!    lo and hi (u32), ξ (f64), bridge (one byte, 0 or 1).
//!
//! Pairs without history are left out, so the checksum does not depend on the Verlet
//! skin or on when the list was last rebuilt.

use crate::engine::state::World;
use sha2::{Digest, Sha256};

/// Hex SHA-256 of the state (see the module doc for the byte layout).
pub fn state_checksum(world: &World) -> String {
    let mut h = Sha256::new();
    h.update(b"swirl-state-v1");
    let d = &world.disks;
    h.update((d.len() as u64).to_le_bytes());
    h.update(world.step.to_le_bytes());
    for i in 0..d.len() {
        for v in [
            d.position[i].x,
            d.position[i].y,
            d.velocity[i].x,
            d.velocity[i].y,
            d.spin[i],
            d.wall_shear[i],
        ] {
            h.update(v.to_bits().to_le_bytes());
        }
    }
    for e in world.pairs.active() {
        h.update(e.lo.to_le_bytes());
        h.update(e.hi.to_le_bytes());
        h.update(e.history.shear_displacement.to_bits().to_le_bytes());
        h.update([u8::from(e.history.bridge)]);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}
