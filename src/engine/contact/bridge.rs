//! Minimal capillary model: a hysteretic, constant-force liquid bridge between wet disks.

use crate::engine::lanes::Real;

/// Bridge parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeLaw {
    /// Attraction magnitude `C`.
    pub strength: f64,
    /// Surface gap `r_crit` beyond which the bridge ruptures.
    pub rupture_distance: f64,
    /// Which normal force loads the Coulomb limit of a bridged contact.
    pub friction_load: FrictionLoad,
}

/// The normal force `N` of the Coulomb limit `μ |N|` of a touching pair that a bridge pulls
/// together. The paper does not say; the two readings differ most for a resting bridged
/// contact, where the elastic force balances the pull, `F_n ≈ C`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionLoad {
    /// `N = F_n`, the spring–dashpot force alone (the default): a resting bridged contact
    /// holds `μ C` of tangential force.
    Elastic,
    /// `N = F_n − C`, the total normal force including the bridge's pull: a resting bridged
    /// contact is nearly frictionless.
    Total,
}

impl FrictionLoad {
    /// `N` from the elastic normal force `F_n` and the bridge's attraction `C` (0 without a
    /// bridge).
    #[inline(always)]
    pub fn normal_load<R: Real>(self, elastic: R, attraction: R) -> R {
        match self {
            FrictionLoad::Elastic => elastic,
            FrictionLoad::Total => elastic - attraction,
        }
    }
}

/// The bridge force of one step and whether the bridge exists after it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeOutcome<R: Real = f64> {
    /// Attraction magnitude along the line of centres (the force on i is `−attraction · n`).
    pub attraction: R,
    /// The bridge exists after this step.
    pub bridge: R::Mask,
}

/// Bridge of a pair at surface gap `g = r − (σ_i + σ_j)/2` (negative in overlap).
///
/// A bridge forms only at contact (`g < 0`); once formed it pulls with `C` during overlap and
/// after separation until `g > r_crit`, when it ruptures and stays absent until the next
/// contact. Two disks closer than `r_crit` that have not touched feel nothing.
#[inline(always)]
pub fn bridge_force<R: Real>(law: &BridgeLaw, gap: R, bridge_before: R::Mask) -> BridgeOutcome<R> {
    let bridge = gap.lt(R::splat(0.0)) | (bridge_before & gap.le(R::splat(law.rupture_distance)));
    BridgeOutcome {
        attraction: R::select(bridge, R::splat(law.strength), R::splat(0.0)),
        bridge,
    }
}
