//! The typed configuration of one state point.
//!
//! Every parameter of the model (`docs/MODEL.md`, Table I of the paper) lives here, with the
//! paper's value as its default. The configuration is read from TOML, overridden field by
//! field with `--set key=value` (by full dotted path or by the paper's symbol), checked for
//! physical consistency, and written back as TOML that reads in again unchanged.

pub use crate::engine::contact::NormalLaw;
use crate::engine::contact::{BridgeLaw, ContactModel, FrictionLoad, HertzScale, SpringDashpot};
use crate::engine::state::{Container, Disks, World};
use crate::engine::step::{Laws, Stepper};
use crate::Vec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;

/// The whole configuration of a run. `Config::default()` is the paper's first snapshot
/// figure: dry disks, N = 250, A = 7, P = 120, γ_b = 0.1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Seed of the ChaCha8 generator that places the disks.
    pub seed: u64,
    pub system: System,
    pub drive: Drive,
    /// Disk–disk contact parameters (Table I, "Particles").
    pub particle: ContactParams,
    /// Disk–wall contact parameters (Table I, "Wall").
    pub wall: ContactParams,
    pub bottom: Bottom,
    pub external: External,
    pub capillary: Capillary,
    pub contact: ContactOptions,
    pub numerics: Numerics,
    pub protocol: Protocol,
    pub order: Order,
    pub output: Output,
}

/// The disks and their container.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct System {
    /// Number of disks `N`.
    pub disks: usize,
    /// Disk diameter `σ` (the unit of length).
    pub disk_diameter: f64,
    /// Disk mass `m` (the unit of mass).
    pub disk_mass: f64,
    /// Container radius `R`.
    pub container_radius: f64,
}

/// The swirling motion of the container: centre at `(A sin 2πt/P, A cos 2πt/P)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Drive {
    /// Swirl amplitude `A`.
    pub amplitude: f64,
    /// Swirl period `P`.
    pub period: f64,
}

/// Spring–dashpot parameters of one kind of contact (disk–disk or disk–wall).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Normal stiffness `k_n`.
    pub normal_stiffness: f64,
    /// `k_t / k_n` (the paper: 2/7).
    pub tangential_stiffness_ratio: f64,
    /// Coulomb friction coefficient `μ`.
    pub friction: f64,
    /// Normal damping rate `γ_n`.
    pub normal_damping: f64,
    /// Tangential damping rate `γ_t`.
    pub tangential_damping: f64,
}

impl ContactParams {
    /// Tangential stiffness `k_t`.
    pub fn tangential_stiffness(&self) -> f64 {
        self.tangential_stiffness_ratio * self.normal_stiffness
    }
}

/// Viscous drag of the container's bottom, `F_b = −γ_b m (v − v_c)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bottom {
    /// `γ_b`.
    pub damping: f64,
}

/// A uniform in-plane body force, `F = m g` on every disk. Not part of the paper's model
/// (its default is zero); validation cases use it as gravity towards a flat wall, and the
/// contact-dense benchmark to press a pile against the wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct External {
    /// Acceleration `g = (g_x, g_y)`.
    pub acceleration: [f64; 2],
}

/// Minimal capillary model of wet disks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Capillary {
    /// Wet disks form capillary bridges; dry ones do not.
    pub wet: bool,
    /// Bridge force magnitude `C`.
    pub strength: f64,
    /// Surface gap `r_crit` beyond which a bridge ruptures.
    pub rupture_distance: f64,
    /// The normal force of a bridged contact's Coulomb limit: `elastic`, the spring–dashpot
    /// force `F_n` (the default), or `total`, `F_n − C` with the bridge's pull.
    pub friction_load: FrictionLoad,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// The `[contact]` section: which normal law, and whether to clamp it.
pub struct ContactOptions {
    /// `hertz` (the paper's) or `linear` (for validation).
    pub normal_law: NormalLaw,
    /// Clamp the normal force at zero (no attraction at the end of a damped contact).
    pub clamp_normal: bool,
    /// The Hertz factor: `diameter`, `sqrt(δ/d)` as the paper writes it (the default), or
    /// `effective-radius`, `sqrt(δ R_eff)` as LAMMPS's `hertz/history` does.
    pub hertz_scale: HertzScale,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Explicit time step. When absent, `dt = P / ceil(P / (t_c / steps_per_contact))`, so
    /// that one drive period holds a whole number of steps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_step: Option<f64>,
    /// Steps per linear contact time `t_c` when the time step is derived (the paper: 50).
    pub steps_per_contact: f64,
    /// Verlet-list skin: the list holds every pair closer than interaction range + skin, and
    /// is rebuilt when some disk has moved more than half the skin. The bits of a run do not
    /// depend on it, only the speed: a thin skin keeps the list short (in a dense cluster
    /// little more than the touching neighbours) while a rebuild costs about six steps;
    /// 0.05 was the fastest of 0.02, 0.05, 0.1 and 0.3 from P = 15 to P = 120
    /// (`reports/performance.md`).
    pub skin: f64,
    /// A run stops as unhealthy when a pair or wall overlap exceeds this fraction of the
    /// contact's diameter: the contacts are too soft for the drive. The default,
    /// `(2 − √3)/2 ≈ 0.134`, is where pair-additive contacts stop describing disks
    /// (`engine::contact::PAIR_ADDITIVE_OVERLAP`). A run also stops on an overlap its time
    /// step does not resolve, a non-finite value or a disk outside the container.
    pub max_overlap: f64,
    /// Accept an explicit `time_step` above `t_c/10` (otherwise an error).
    pub allow_large_time_step: bool,
}

/// The protocol of a state point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Protocol {
    /// Number of drive cycles (the paper: 100; the default here: 10, so that the default run
    /// finishes in minutes; `swirl run --paper` sets 100).
    pub cycles: u64,
    /// Fraction of the cycles, at the end of the run, over which the order fractions are
    /// averaged (the paper: the last 80 of 100).
    pub average_fraction: f64,
    /// Order-analysis samples per drive cycle.
    pub samples_per_cycle: u64,
}

/// The q6 analysis and its classification rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Order {
    /// Neighbour cutoff `r_q` (centre distance).
    pub cutoff: f64,
    /// q6 value of the hexagonal class centre (the six-bond star, 0.7408).
    pub hexagonal_q6: f64,
    /// q6 value of the square class centre (the four-bond star, 0.5863).
    pub square_q6: f64,
    /// Half-width of both class windows.
    pub window: f64,
    /// Disks with fewer neighbours are disordered.
    pub min_neighbors: usize,
    /// A hexagonal disk also needs at least this many neighbours (6: the six of the
    /// triangular lattice; 3: any disk whose q6 falls in the window, such as a crystallite's
    /// surface disks).
    pub hexagonal_min_neighbors: usize,
    /// A square disk needs exactly four neighbours (the four of the square lattice).
    pub square_exactly_four: bool,
    /// How a disk's q6 is read against the reference values (docs/MODEL.md, "The readings
    /// of the classification"): windows around each value, the nearest value, crystalline
    /// first and then its symmetry, or each disk's q6 averaged over the averaging window.
    pub scheme: Scheme,
}

/// How the q6 of a disk is read against the paper's reference values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Hexagonal within `window` of the hexagonal value, square within `window` of the square
    /// value, else disordered.
    #[default]
    Windows,
    /// The nearest of the three reference values (square, hexagon, chain = 1), each owning
    /// the q6 up to half-way to its neighbours (the square value as far below as above):
    /// no free width.
    Nearest,
    /// Crystalline first (q6 within `window` of either ordered value), then its symmetry:
    /// hexagonal where `|ψ_6| ≥ |ψ_4|`, square otherwise.
    TwoStage,
    /// Each disk's q6 (and neighbour count) averaged over the samples of the averaging window
    /// at which it has at least `min_neighbors` neighbours, then read by the windows; a disk
    /// with such samples in less than half of the window is disordered. Applied to a finished
    /// run's order record; the samples of the time series are read by the windows.
    TimeAveraged,
}

impl Scheme {
    pub const ALL: [Scheme; 4] = [
        Scheme::Windows,
        Scheme::Nearest,
        Scheme::TwoStage,
        Scheme::TimeAveraged,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Scheme::Windows => "windows",
            Scheme::Nearest => "nearest",
            Scheme::TwoStage => "two-stage",
            Scheme::TimeAveraged => "time-averaged",
        }
    }

    pub fn parse(text: &str) -> Result<Scheme, String> {
        Scheme::ALL
            .into_iter()
            .find(|s| s.name() == text)
            .ok_or_else(|| {
                format!(
                    "unknown scheme {text:?}: one of {}",
                    Scheme::ALL.map(Scheme::name).join(", ")
                )
            })
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Cycles (t/P) at which snapshots are written; the final state is always written.
    pub snapshot_cycles: Vec<u64>,
    /// Width and height of the PNG snapshots in pixels.
    pub image_size: u32,
    /// Frames per drive cycle appended to `trajectory.xyz` (one extended XYZ file that OVITO
    /// plays as an animation); 0 writes none. Frames are taken at the order samples, so the
    /// value must divide `protocol.samples_per_cycle`.
    pub trajectory_per_cycle: u64,
    /// The frame of the positions and velocities in the extended XYZ snapshots and
    /// trajectory: `lab` (the fixed frame the dynamics runs in; the container's centre moves
    /// on its circle of radius A) or `container` (relative to the container's centre and
    /// velocity: the pile stays in place, as the PNG snapshots show it). Every frame says
    /// which in its comment line, and swirl reads either back into the lab frame.
    pub frame: Frame,
}

/// The frame of written positions and velocities (`output.frame`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    #[default]
    Lab,
    Container,
}

impl Frame {
    pub fn name(self) -> &'static str {
        match self {
            Frame::Lab => "lab",
            Frame::Container => "container",
        }
    }
}

impl Default for Config {
    fn default() -> Self {
        Config {
            seed: 1,
            system: System::default(),
            drive: Drive::default(),
            particle: ContactParams {
                normal_stiffness: 1e6,
                tangential_stiffness_ratio: 2.0 / 7.0,
                friction: 0.9,
                normal_damping: 60.0,
                tangential_damping: 0.0,
            },
            wall: ContactParams {
                normal_stiffness: 1e6,
                tangential_stiffness_ratio: 2.0 / 7.0,
                friction: 0.5,
                normal_damping: 60.0,
                tangential_damping: 30.0,
            },
            bottom: Bottom::default(),
            external: External::default(),
            capillary: Capillary::default(),
            contact: ContactOptions::default(),
            numerics: Numerics::default(),
            protocol: Protocol::default(),
            order: Order::default(),
            output: Output::default(),
        }
    }
}

impl Default for System {
    fn default() -> Self {
        System {
            disks: 250,
            disk_diameter: 1.0,
            disk_mass: 1.0,
            container_radius: 12.25,
        }
    }
}

impl Default for Drive {
    fn default() -> Self {
        Drive {
            amplitude: 7.0,
            period: 120.0,
        }
    }
}

impl Default for Bottom {
    fn default() -> Self {
        Bottom { damping: 0.1 }
    }
}

impl Default for External {
    fn default() -> Self {
        External {
            acceleration: [0.0, 0.0],
        }
    }
}

impl Default for Capillary {
    fn default() -> Self {
        Capillary {
            wet: false,
            strength: 10.0,
            rupture_distance: 0.1,
            friction_load: FrictionLoad::Elastic,
        }
    }
}

impl Default for ContactOptions {
    fn default() -> Self {
        ContactOptions {
            normal_law: NormalLaw::Hertz,
            clamp_normal: false,
            hertz_scale: HertzScale::Diameter,
        }
    }
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            time_step: None,
            steps_per_contact: 50.0,
            skin: 0.05,
            max_overlap: crate::engine::contact::PAIR_ADDITIVE_OVERLAP,
            allow_large_time_step: false,
        }
    }
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol {
            cycles: 10,
            average_fraction: 0.8,
            samples_per_cycle: 20,
        }
    }
}

/// The default rule is the one validation case 13 picks on reference packings by a criterion
/// stated in advance (at most 5 % ordered on amorphous packings, lattices with noise 0.02σ
/// recognised, then the most of a crystallite read as hexagonal); docs/MODEL.md.
impl Default for Order {
    fn default() -> Self {
        Order::coordination()
    }
}

impl Order {
    /// The coordination reading of the paper's Table II (`analysis::order::reading`): windows
    /// ±0.03 around the hexagonal and square values, a hexagonal disk with at least 6
    /// neighbours, a square one with exactly 4, neighbours within 1.2 σ, at least 3.
    pub fn coordination() -> Order {
        Order {
            cutoff: 1.2,
            hexagonal_q6: 0.7408,
            square_q6: 0.5863,
            window: 0.03,
            min_neighbors: 3,
            hexagonal_min_neighbors: 6,
            square_exactly_four: true,
            scheme: Scheme::Windows,
        }
    }
}

impl Default for Output {
    fn default() -> Self {
        Output {
            snapshot_cycles: vec![1, 5, 25],
            image_size: 800,
            trajectory_per_cycle: 0,
            frame: Frame::Lab,
        }
    }
}

/// A configuration that cannot be read or run, with what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError(pub String);

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ConfigError {}

/// One of the paper's symbols: what `--set` and sweep files accept, the field it names, and
/// how figures label it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Symbol {
    pub symbol: &'static str,
    pub key: &'static str,
    pub label: &'static str,
}

/// The paper's symbols: the one table that `--set`, sweep files, results and figures use.
pub const SYMBOLS: &[Symbol] = &[
    Symbol {
        symbol: "A",
        key: "drive.amplitude",
        label: "A / σ",
    },
    Symbol {
        symbol: "P",
        key: "drive.period",
        label: "P / t0",
    },
    Symbol {
        symbol: "N",
        key: "system.disks",
        label: "N",
    },
    Symbol {
        symbol: "R",
        key: "system.container_radius",
        label: "R / σ",
    },
    Symbol {
        symbol: "gamma_b",
        key: "bottom.damping",
        label: "γ_b",
    },
    Symbol {
        symbol: "wet",
        key: "capillary.wet",
        label: "wet",
    },
    Symbol {
        symbol: "C",
        key: "capillary.strength",
        label: "C",
    },
    Symbol {
        symbol: "r_crit",
        key: "capillary.rupture_distance",
        label: "r_crit / σ",
    },
    Symbol {
        symbol: "seed",
        key: "seed",
        label: "seed",
    },
    Symbol {
        symbol: "cycles",
        key: "protocol.cycles",
        label: "cycles",
    },
];

/// The symbol of the table, by its symbol or by its dotted key.
pub fn symbol(name: &str) -> Option<&'static Symbol> {
    SYMBOLS.iter().find(|s| s.symbol == name || s.key == name)
}

impl Config {
    /// Parse a TOML document; `origin` names it in error messages, which read
    /// `origin:line:column: key: what is wrong` (the position of the offending key or value;
    /// an unknown key gets the nearest valid name suggested).
    pub fn from_toml(text: &str, origin: &str) -> Result<Config, ConfigError> {
        let user: toml::Table = toml::from_str(text).map_err(|e| {
            let at = e.span().map_or_else(
                || origin.to_owned(),
                |s| {
                    let (line, column) = line_column(text, s.start);
                    format!("{origin}:{line}:{column}")
                },
            );
            ConfigError(format!("{at}: TOML syntax: {}", e.message().trim()))
        })?;
        // Every value of the file goes onto the defaults one at a time, so a section given
        // in part keeps the paper's values for the rest, and an error names its key.
        let mut tree = toml::Value::try_from(Config::default()).expect("a Config converts");
        let mut leaves = Vec::new();
        collect_leaves(&user, &mut Vec::new(), &mut leaves);
        for (path, value) in leaves {
            let dotted = path.join(".");
            let at = locate_key(text, &dotted).map_or_else(
                || origin.to_owned(),
                |(line, column)| format!("{origin}:{line}:{column}"),
            );
            set_path(&mut tree, &path, value).map_err(|e| {
                let hint = unknown_section_hint(&e);
                ConfigError(format!("{at}: {dotted}: {e}{hint}"))
            })?;
            tree.clone().try_into::<Config>().map_err(|e| {
                let message = e.message().trim().to_owned();
                ConfigError(format!("{at}: {dotted}: {message}{}", suggestion(&message)))
            })?;
        }
        let config: Config = tree
            .try_into()
            .map_err(|e: toml::de::Error| ConfigError(format!("{origin}: {}", e.message())))?;
        config.validate().map_err(|e| {
            // Validation messages start with the dotted key; point at it in the file.
            let key = e.0.split_once(": ").map_or("", |(k, _)| k);
            match locate_key(text, key) {
                Some((line, column)) => ConfigError(format!("{origin}:{line}:{column}: {e}")),
                None => ConfigError(format!("{origin}: {e}")),
            }
        })?;
        Ok(config)
    }

    /// The configuration as TOML that `from_toml` reads back to the same value.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a Config always serialises to TOML")
    }

    /// Apply `--set key=value` overrides in order. A key is a dotted path (`drive.period`)
    /// or one of the paper's symbols (`P`); the value is a TOML value (`120`, `true`,
    /// `"linear"`, `[1, 5]`), and a bare word is taken as a string.
    pub fn with_overrides(&self, overrides: &[String]) -> Result<Config, ConfigError> {
        let mut tree = toml::Value::try_from(self).expect("a Config always converts to TOML");
        let mut config = self.clone();
        for item in overrides {
            let (key, raw) = item.split_once('=').ok_or_else(|| {
                ConfigError(format!(
                    "--set {item}: expected key=value, e.g. --set A=9.5"
                ))
            })?;
            let key = key.trim();
            let path = resolve_key(key)?;
            let value = parse_value(raw.trim());
            set_path(&mut tree, &path, value)
                .map_err(|e| ConfigError(format!("--set {item}: `{}` {e}", path.join("."))))?;
            // Read the tree back after each override, so that a type error names its key.
            config = tree.clone().try_into().map_err(|e: toml::de::Error| {
                ConfigError(format!(
                    "--set {item}: `{}`: {}",
                    path.join("."),
                    e.message()
                ))
            })?;
        }
        config
            .validate()
            .map_err(|e| ConfigError(format!("--set: {e}")))?;
        Ok(config)
    }

    /// Linear contact time of a disk pair, `t_c = π (k_n/m_eff − γ_n²/4)^(−1/2)`, with
    /// `m_eff = m/2`. `None` when the contact is overdamped.
    pub fn contact_time(&self) -> Option<f64> {
        let m_eff = self.system.disk_mass / 2.0;
        let omega_sq = self.particle.normal_stiffness / m_eff
            - self.particle.normal_damping * self.particle.normal_damping / 4.0;
        (omega_sq > 0.0).then(|| PI / omega_sq.sqrt())
    }

    /// The time step of the run: the explicit one, or `t_c / steps_per_contact` rounded down
    /// so that a drive period holds a whole number of steps.
    pub fn time_step(&self) -> f64 {
        match self.numerics.time_step {
            Some(dt) => dt,
            None => {
                let target =
                    self.contact_time().unwrap_or(f64::NAN) / self.numerics.steps_per_contact;
                self.drive.period / (self.drive.period / target).ceil()
            }
        }
    }

    /// Steps in one drive period (rounded to the nearest whole number for explicit steps).
    pub fn steps_per_cycle(&self) -> u64 {
        (self.drive.period / self.time_step()).round().max(1.0) as u64
    }

    /// The spring–dashpot of one kind of contact with this file's `[contact]` options.
    pub fn spring_dashpot(&self, params: &ContactParams) -> SpringDashpot {
        SpringDashpot {
            normal_stiffness: params.normal_stiffness,
            tangential_stiffness: params.tangential_stiffness(),
            friction: params.friction,
            normal_damping: params.normal_damping,
            tangential_damping: params.tangential_damping,
            law: self.contact.normal_law,
            clamp_normal: self.contact.clamp_normal,
            hertz_scale: self.contact.hertz_scale,
        }
    }

    /// The disk–disk contact model: `[particle]`, and `[capillary]` for wet disks.
    pub fn pair_model(&self) -> ContactModel {
        ContactModel {
            spring_dashpot: self.spring_dashpot(&self.particle),
            bridge: self.capillary.wet.then_some(BridgeLaw {
                strength: self.capillary.strength,
                rupture_distance: self.capillary.rupture_distance,
                friction_load: self.capillary.friction_load,
            }),
        }
    }

    /// The disk–wall contact model: `[wall]`, never a bridge.
    pub fn wall_model(&self) -> ContactModel {
        ContactModel {
            spring_dashpot: self.spring_dashpot(&self.wall),
            bridge: None,
        }
    }

    /// Every law of the engine.
    pub fn laws(&self) -> Laws {
        Laws {
            pair: self.pair_model(),
            wall: self.wall_model(),
            bottom_damping: self.bottom.damping,
            body_acceleration: Vec2::from(self.external.acceleration),
        }
    }

    /// A stepper with these laws and this file's Verlet skin.
    pub fn stepper(&self) -> Stepper {
        Stepper::new(self.laws(), self.numerics.skin)
    }

    /// The container and its drive.
    pub fn container(&self) -> Container {
        Container {
            radius: self.system.container_radius,
            amplitude: self.drive.amplitude,
            period: self.drive.period,
        }
    }

    /// `disks` in this container at time zero, with this file's time step.
    pub fn world(&self, disks: Disks) -> World {
        World::new(disks, self.container(), self.time_step())
    }

    /// Filling fraction `N (σ/2)² / R²`.
    pub fn filling_fraction(&self) -> f64 {
        let s = &self.system;
        s.disks as f64 * (s.disk_diameter / 2.0).powi(2) / (s.container_radius * s.container_radius)
    }

    /// Check ranges and physical consistency; the message names the offending key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let err = |key: &str, msg: &str| Err(ConfigError(format!("{key}: {msg}")));
        let positive = |key: &str, v: f64| -> Result<(), ConfigError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ConfigError(format!(
                    "{key}: must be a finite number > 0, got {v}"
                )))
            }
        };
        let non_negative = |key: &str, v: f64| -> Result<(), ConfigError> {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(ConfigError(format!(
                    "{key}: must be a finite number >= 0, got {v}"
                )))
            }
        };
        let s = &self.system;
        if s.disks == 0 {
            return err("system.disks", "need at least one disk");
        }
        positive("system.disk_diameter", s.disk_diameter)?;
        positive("system.disk_mass", s.disk_mass)?;
        positive("system.container_radius", s.container_radius)?;
        if s.container_radius <= s.disk_diameter / 2.0 {
            return err(
                "system.container_radius",
                &format!(
                    "a container of radius {} cannot hold a disk of diameter {}",
                    s.container_radius, s.disk_diameter
                ),
            );
        }
        non_negative("drive.amplitude", self.drive.amplitude)?;
        positive("drive.period", self.drive.period)?;
        for (name, c) in [("particle", &self.particle), ("wall", &self.wall)] {
            positive(&format!("{name}.normal_stiffness"), c.normal_stiffness)?;
            positive(
                &format!("{name}.tangential_stiffness_ratio"),
                c.tangential_stiffness_ratio,
            )?;
            non_negative(&format!("{name}.friction"), c.friction)?;
            non_negative(&format!("{name}.normal_damping"), c.normal_damping)?;
            non_negative(&format!("{name}.tangential_damping"), c.tangential_damping)?;
        }
        non_negative("bottom.damping", self.bottom.damping)?;
        if !self.external.acceleration.iter().all(|g| g.is_finite()) {
            return err("external.acceleration", "must be two finite numbers");
        }
        non_negative("capillary.strength", self.capillary.strength)?;
        non_negative(
            "capillary.rupture_distance",
            self.capillary.rupture_distance,
        )?;
        positive(
            "numerics.steps_per_contact",
            self.numerics.steps_per_contact,
        )?;
        non_negative("numerics.skin", self.numerics.skin)?;
        positive("numerics.max_overlap", self.numerics.max_overlap)?;
        let t_c = match self.contact_time() {
            Some(t) => t,
            None => {
                return err(
                    "particle.normal_damping",
                    "the pair contact is overdamped (γ_n²/4 ≥ k_n/m_eff): no contact time t_c",
                )
            }
        };
        if let Some(dt) = self.numerics.time_step {
            positive("numerics.time_step", dt)?;
            if dt > t_c / 10.0 && !self.numerics.allow_large_time_step {
                return err(
                    "numerics.time_step",
                    &format!(
                        "{dt} is above t_c/10 = {:.4e}: contacts would not be resolved \
                         (set numerics.allow_large_time_step = true to run anyway)",
                        t_c / 10.0
                    ),
                );
            }
        } else if self.numerics.steps_per_contact < 10.0 {
            return err(
                "numerics.steps_per_contact",
                "fewer than 10 steps per contact time do not resolve a contact",
            );
        }
        if self.protocol.cycles == 0 {
            return err("protocol.cycles", "need at least one cycle");
        }
        if !(self.protocol.average_fraction > 0.0 && self.protocol.average_fraction <= 1.0) {
            return err("protocol.average_fraction", "must lie in (0, 1]");
        }
        if self.protocol.samples_per_cycle == 0 {
            return err(
                "protocol.samples_per_cycle",
                "need at least one sample per cycle",
            );
        }
        if self.protocol.samples_per_cycle > self.steps_per_cycle() {
            return err(
                "protocol.samples_per_cycle",
                "more samples than steps in a cycle",
            );
        }
        positive("order.cutoff", self.order.cutoff)?;
        for (key, q) in [
            ("order.hexagonal_q6", self.order.hexagonal_q6),
            ("order.square_q6", self.order.square_q6),
        ] {
            if !(q > 0.0 && q <= 1.0) {
                return err(key, &format!("q6 lies in (0, 1], got {q}"));
            }
        }
        non_negative("order.window", self.order.window)?;
        let gap = (self.order.hexagonal_q6 - self.order.square_q6).abs();
        if 2.0 * self.order.window >= gap {
            return err(
                "order.window",
                &format!(
                    "is {}, so the hexagonal window around {} and the square window around {} \
                     overlap (a disk would be both); it must be below half their distance, {:.4}",
                    self.order.window,
                    self.order.hexagonal_q6,
                    self.order.square_q6,
                    gap / 2.0
                ),
            );
        }
        if self.output.image_size < 16 || self.output.image_size > 8192 {
            return err("output.image_size", "must lie between 16 and 8192 pixels");
        }
        let (frames, samples) = (
            self.output.trajectory_per_cycle,
            self.protocol.samples_per_cycle,
        );
        if frames > 0 && samples % frames != 0 {
            return err(
                "output.trajectory_per_cycle",
                &format!(
                    "is {frames}, which does not divide protocol.samples_per_cycle = {samples}: \
                     trajectory frames are taken at the order samples"
                ),
            );
        }
        Ok(())
    }
}

/// The values of a TOML table with their paths, in document order (arrays are values).
fn collect_leaves(
    table: &toml::Table,
    prefix: &mut Vec<String>,
    out: &mut Vec<(Vec<String>, toml::Value)>,
) {
    for (key, value) in table {
        prefix.push(key.clone());
        match value {
            toml::Value::Table(t) => collect_leaves(t, prefix, out),
            v => out.push((prefix.clone(), v.clone())),
        }
        prefix.pop();
    }
}

/// For "no section `x`": the nearest section name.
fn unknown_section_hint(message: &str) -> String {
    let Some(name) = message
        .strip_prefix("no section `")
        .and_then(|r| r.strip_suffix('`'))
    else {
        return String::new();
    };
    let sections = [
        "system",
        "drive",
        "particle",
        "wall",
        "bottom",
        "external",
        "capillary",
        "contact",
        "numerics",
        "protocol",
        "order",
        "output",
    ];
    let nearest = sections
        .iter()
        .min_by_key(|s| strsim::levenshtein(s, name))
        .expect("not empty");
    format!("; did you mean `[{nearest}]`?")
}

/// 1-based line and column of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Where a dotted key is written in a TOML text, if it is.
fn locate_key(text: &str, dotted: &str) -> Option<(usize, usize)> {
    let doc = toml_edit::ImDocument::parse(text).ok()?;
    let mut parts: Vec<&str> = dotted.split('.').collect();
    let last = parts.pop()?;
    let mut table: &dyn toml_edit::TableLike = doc.as_table();
    for part in parts {
        table = table.get(part)?.as_table_like()?;
    }
    let (key, _) = table.get_key_value(last)?;
    key.span().map(|s| line_column(text, s.start))
}

/// For serde's "unknown field `x`, expected one of `a`, `b`": the nearest valid name.
fn suggestion(message: &str) -> String {
    let Some(rest) = message.strip_prefix("unknown field `") else {
        return String::new();
    };
    let Some((unknown, expected)) = rest.split_once('`') else {
        return String::new();
    };
    let nearest = expected
        .split('`')
        .skip(1)
        .step_by(2)
        .min_by_key(|c| strsim::levenshtein(c, unknown));
    nearest.map_or(String::new(), |n| format!("; did you mean `{n}`?"))
}

/// Map a `--set` key to its dotted path, accepting the paper's symbols.
pub fn resolve_key(key: &str) -> Result<Vec<String>, ConfigError> {
    let dotted = SYMBOLS
        .iter()
        .find(|s| s.symbol == key)
        .map(|s| s.key)
        .unwrap_or(key);
    let known = all_keys();
    if known.iter().any(|k| k == dotted) {
        return Ok(dotted.split('.').map(str::to_owned).collect());
    }
    Err(ConfigError(format!(
        "--set {key}: unknown key; did you mean {}? (`swirl config` lists every key; the \
         paper's symbols are {})",
        nearest_key(key, &known),
        SYMBOLS
            .iter()
            .map(|s| s.symbol)
            .collect::<Vec<_>>()
            .join(", ")
    )))
}

/// The known key nearest to `key`, by edit distance to the whole dotted path, to its last
/// part (`amplitud` → `drive.amplitude`) and to the paper's symbols, ignoring case; quoted,
/// with its symbol where it has one.
fn nearest_key(key: &str, known: &[String]) -> String {
    let lower = key.to_ascii_lowercase();
    let distance = |candidate: &str| {
        let c = candidate.to_ascii_lowercase();
        let leaf = c.rsplit('.').next().unwrap_or(&c).to_owned();
        strsim::levenshtein(&c, &lower).min(strsim::levenshtein(&leaf, &lower))
    };
    let best_key = known.iter().min_by_key(|k| distance(k));
    let best_symbol = SYMBOLS.iter().min_by_key(|s| distance(s.symbol));
    let symbol_of = |k: &str| SYMBOLS.iter().find(|s| s.key == k).map(|s| s.symbol);
    match (best_key, best_symbol) {
        (Some(k), Some(s)) if distance(s.symbol) < distance(k) => {
            format!("`{}` (`{}`)", s.symbol, s.key)
        }
        (Some(k), _) => match symbol_of(k) {
            Some(sym) => format!("`{k}` (symbol `{sym}`)"),
            None => format!("`{k}`"),
        },
        _ => "a key of `swirl config`".to_owned(),
    }
}

/// Every settable dotted path of the configuration (leaves of the default TOML tree, plus
/// the optional time step).
pub fn all_keys() -> Vec<String> {
    fn walk(prefix: &str, value: &toml::Value, out: &mut Vec<String>) {
        if let toml::Value::Table(table) = value {
            for (k, v) in table {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                walk(&path, v, out);
            }
        } else {
            out.push(prefix.to_owned());
        }
    }
    let tree = toml::Value::try_from(Config::default()).expect("default converts");
    let mut keys = Vec::new();
    walk("", &tree, &mut keys);
    keys.push("numerics.time_step".to_owned());
    keys
}

fn parse_value(raw: &str) -> toml::Value {
    match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut table) => table.remove("v").expect("just parsed"),
        Err(_) => toml::Value::String(raw.to_owned()),
    }
}

fn set_path(tree: &mut toml::Value, path: &[String], value: toml::Value) -> Result<(), String> {
    let (last, parents) = path.split_last().expect("paths are never empty");
    let mut node = tree;
    for part in parents {
        node = node
            .as_table_mut()
            .and_then(|t| t.get_mut(part))
            .ok_or_else(|| format!("no section `{part}`"))?;
    }
    let table = node.as_table_mut().ok_or("not a section")?;
    // An integer given for a float field (`A=9`) is meant as that float.
    let value = match (table.get(last), value) {
        (Some(toml::Value::Float(_)), toml::Value::Integer(i)) => toml::Value::Float(i as f64),
        (None, toml::Value::Integer(i)) if last == "time_step" => toml::Value::Float(i as f64),
        (_, v) => v,
    };
    if let Some(old) = table.get(last) {
        if std::mem::discriminant(old) != std::mem::discriminant(&value) {
            let (wanted, example) = match old {
                toml::Value::Float(_) | toml::Value::Integer(_) => ("a number", "9.5"),
                toml::Value::Boolean(_) => ("true or false", "true"),
                toml::Value::Array(_) => ("a list", "[1, 5, 25]"),
                toml::Value::String(_) => ("a word in quotes", "\"hertz\""),
                _ => ("a table", "{ … }"),
            };
            let given = match &value {
                toml::Value::String(text) => format!("`{text}`"),
                other => format!("`{other}`"),
            };
            return Err(format!(
                "takes {wanted} (e.g. {example}); {given} is not one"
            ));
        }
    }
    table.insert(last.clone(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_time_step_is_contact_time_over_fifty_rounded_to_whole_periods() {
        let c = Config::default();
        let t_c = c.contact_time().unwrap();
        assert!((t_c - 2.221941e-3).abs() < 1e-9, "t_c = {t_c}");
        let dt = c.time_step();
        assert!(dt <= t_c / 50.0 && dt > t_c / 50.0 * (1.0 - 1e-6));
        assert_eq!(c.steps_per_cycle() as f64 * dt, c.drive.period);
    }

    #[test]
    fn filling_fraction_of_the_default_is_the_papers_042() {
        assert!((Config::default().filling_fraction() - 0.4165).abs() < 1e-4);
    }
}
