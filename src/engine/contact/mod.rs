//! Contact laws, one per file, each a small pure function, and the one contact model that
//! composes them (`model.rs`).
//!
//! Sign conventions, written once: for a pair (i, j) the normal `n` points from j to i,
//! the tangent is `t = ẑ × n = (−n_y, n_x)`, the overlap `δ = (σ_i + σ_j)/2 − r` is positive
//! in contact, a positive normal force pushes i away from j, and all forces returned are the
//! force on i (j feels the opposite). The wall is a contact partner of infinite mass that
//! sits where j would be, so the same model serves both: `pair.rs` and `wall.rs` only build
//! the [`ContactGeometry`].
//!
//! Adding a law: a file with its pure function, generic over
//! [`crate::engine::lanes::Real`] and free of branches on the data, a field in
//! [`ContactModel`] (an `Option` when only some contacts have it), and its term in
//! [`ContactModel::evaluate`]; the scalar pair law, the wall and the pair pass all call that
//! one function.

/// The overlap at which pair-additive contacts stop describing disks, as a fraction of the
/// contact's diameter: `(2 − √3)/2 ≈ 0.134`. The contact region of an overlap `δ` is a lens
/// of half-width `a = sqrt(R δ − δ²/4)`; a disk's six close-packed neighbours touch it 60°
/// apart, at points a chord `R` apart, and their lenses meet when `a = R/2`, that is at
/// `δ = (2 − √3) R`. Beyond it one disk's material is counted in two contacts. The default
/// of `numerics.max_overlap`; a property of the contact geometry, so it lives below both the
/// configuration and the health check that use it.
pub const PAIR_ADDITIVE_OVERLAP: f64 = 1.0 - 0.866_025_403_784_438_6;

pub mod bridge;
pub mod drag;
pub mod model;
pub mod normal;
pub mod pair;
pub mod tangential;
pub mod wall;

pub use bridge::{bridge_force, BridgeLaw, BridgeOutcome, FrictionLoad};
pub use drag::bottom_drag;
pub use model::{ContactGeometry, ContactMemory, ContactModel, ContactOutcome, SpringDashpot};
pub use normal::{
    contact_factor, hertz_argument, normal_elastic_energy, normal_force, normal_stiffness,
    HertzScale, NormalLaw,
};
pub use pair::{
    pair_geometry, pair_interaction, pair_sizes, sized_pair_geometry, PairHistory, PairKinematics,
    PairOutcome, PairSizes,
};
pub use tangential::{is_first_step, slip_interval, tangential_force, TangentialOutcome};
pub use wall::{
    can_touch_wall, wall_clearance_sq, wall_contact, wall_geometry, WallContact, WallKinematics,
};
