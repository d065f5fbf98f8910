//! Studies: a grid of state points read from a sweep file, the fidelity it runs at, the slice
//! of it one cluster task runs, and the results table (`results.csv`) that `swirl merge`
//! joins and `swirl plot` draws.
//!
//! A sweep file (`validation/paper/*.toml` holds one per figure of the paper):
//! ```toml
//! title = "Dry f_hex against P at A = 6 for several γ_b"
//! paper = "For γ_b = 0.01 and 0.05 … f_hex ≈ 0.3 …"   # the paper's words, for the report
//! seeds = [1]
//! [set]                       # fixed settings, keys as for `swirl run --set`
//! A = 6
//! [[vary]]                    # one axis of the grid; the grid is every combination
//! key = "P"
//! values = [20, 40, 60, 80, 100, 120, 140]
//! quick = [20, 50, 80, 110, 140]   # the coarser values of --fidelity quick
//! coarse = [20, 60, 100, 140]      # where --refine starts (default: values)
//! [quick]
//! cycles = 10                 # the protocol of --fidelity quick
//! average_fraction = 0.5
//! [plot]
//! kind = "curves"             # curves | diagram | snapshots
//! x = "P"
//! series = "gamma_b"
//! [refine]                    # swirl sweep --refine: along the contour (study::refine)
//! quantity = "f_ordered"      # f_hex + f_sq; or f_hex, f_sq
//! level = 0.25
//! resolution = { P = 20 }     # bisect until neighbours are this close
//! error = { P = 10 }          # then seeds until the crossing is known to this
//! ```

use crate::config::Config;
use crate::protocol::run::RunSummary;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// How faithful to the paper's protocol a sweep is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fidelity {
    /// 100 cycles, averaged over the last 80, `dt = t_c/50`, the file's full grid.
    Paper,
    /// The file's `[quick]` protocol and `quick` values: minutes instead of hours.
    Quick,
    /// The settings exactly as given (`swirl sweep --vary` without a sweep file).
    AsGiven,
}

impl Fidelity {
    pub fn parse(text: &str) -> Result<Fidelity, String> {
        match text {
            "paper" => Ok(Fidelity::Paper),
            "quick" => Ok(Fidelity::Quick),
            _ => Err(format!(
                "--fidelity {text}: expected `paper` (the paper's protocol) or `quick`"
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Fidelity::Paper => "paper",
            Fidelity::Quick => "quick",
            Fidelity::AsGiven => "as-given",
        }
    }
}

/// One axis of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    pub key: String,
    pub values: Vec<toml::Value>,
    /// The values at quick fidelity (default: `values`).
    #[serde(default)]
    pub quick: Option<Vec<toml::Value>>,
    /// The coarse grid `swirl sweep --refine` starts from (default: `values`).
    #[serde(default)]
    pub coarse: Option<Vec<toml::Value>>,
}

/// The protocol of `--fidelity quick`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuickProtocol {
    #[serde(default = "QuickProtocol::default_cycles")]
    pub cycles: u64,
    #[serde(default = "QuickProtocol::default_average_fraction")]
    pub average_fraction: f64,
    /// Seeds at quick fidelity (default: the file's `seeds`).
    #[serde(default)]
    pub seeds: Option<Vec<u64>>,
}

impl QuickProtocol {
    fn default_cycles() -> u64 {
        10
    }
    fn default_average_fraction() -> f64 {
        0.5
    }
}

impl Default for QuickProtocol {
    fn default() -> Self {
        QuickProtocol {
            cycles: Self::default_cycles(),
            average_fraction: Self::default_average_fraction(),
            seeds: None,
        }
    }
}

/// What `swirl plot` draws from a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlotKind {
    /// A quantity against `x`, one line per value of `series`, error bars from seeds or blocks.
    Curves,
    /// Coloured points in the (`x`, `y`) plane, one panel per quantity.
    Diagram,
    /// Snapshot panels: one row per point, one column per cycle in `cycles`.
    Snapshots,
    /// Every seed of each point, with the mean and the seed-to-seed standard deviation.
    Seeds,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    pub kind: PlotKind,
    #[serde(default)]
    pub x: Option<String>,
    #[serde(default)]
    pub y: Option<String>,
    #[serde(default)]
    pub series: Option<String>,
    /// `f_hex`, `f_sq`.
    #[serde(default = "PlotSpec::default_quantities")]
    pub quantities: Vec<String>,
    /// Snapshot cycles (t/P) shown by a snapshot panel.
    #[serde(default)]
    pub cycles: Vec<u64>,
    /// Diagrams: draw the dashed line where the ordered fraction `f_hex + f_sq` crosses this
    /// value (the paper's region boundaries: 0.25 dry, 0.6 wet).
    #[serde(default)]
    pub ordered_contour: Option<f64>,
}

impl PlotSpec {
    fn default_quantities() -> Vec<String> {
        vec!["f_hex".into()]
    }
}

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    pub title: String,
    /// The paper's own statement about this figure.
    #[serde(default)]
    pub paper: String,
    /// Fixed settings, `key = value` as for `--set`.
    #[serde(default)]
    pub set: toml::Table,
    /// State points given one by one, each a table of settings (`{ A = 7, P = 120 }`); they
    /// form the grid's first axis.
    #[serde(default)]
    pub points: Vec<toml::Table>,
    #[serde(default)]
    pub vary: Vec<Axis>,
    /// Seeds run at every grid point (default: the configured seed).
    #[serde(default)]
    pub seeds: Vec<u64>,
    #[serde(default)]
    pub quick: QuickProtocol,
    #[serde(default)]
    pub plot: Option<PlotSpec>,
    /// How `swirl sweep --refine` refines a contour from the coarse grid.
    #[serde(default)]
    pub refine: Option<crate::study::refine::RefineSpec>,
}

impl SweepFile {
    pub fn parse(text: &str, origin: &str) -> Result<SweepFile, String> {
        let file: SweepFile = toml::from_str(text).map_err(|e| format!("{origin}: {e}"))?;
        for axis in &file.vary {
            if file.set.contains_key(axis.key.trim()) {
                return Err(format!(
                    "{origin}: `{}` is both in [set] and varied by [[vary]]",
                    axis.key
                ));
            }
            if axis.values.is_empty() || axis.quick.as_ref().is_some_and(|q| q.is_empty()) {
                return Err(format!("{origin}: [[vary]] {}: no values", axis.key));
            }
        }
        if !(file.quick.average_fraction > 0.0 && file.quick.average_fraction <= 1.0) {
            return Err(format!(
                "{origin}: quick.average_fraction = {}: must lie in (0, 1]",
                file.quick.average_fraction
            ));
        }
        if file.quick.cycles == 0 {
            return Err(format!("{origin}: quick.cycles must be at least 1"));
        }
        if let Some(axis) = file
            .vary
            .iter()
            .find(|a| a.coarse.as_ref().is_some_and(|c| c.is_empty()))
        {
            return Err(format!("{origin}: [[vary]] {}: no coarse values", axis.key));
        }
        if let Some(refine) = &file.refine {
            let keys: Vec<&str> = file.vary.iter().map(|a| a.key.trim()).collect();
            refine.check(&keys, origin)?;
            if !file.points.is_empty() {
                return Err(format!(
                    "{origin}: [refine] refines along [[vary]] axes; a sweep with a `points` \
                     list has no lines between its points to bisect"
                ));
            }
            if file.seeds.is_empty() {
                return Err(format!(
                    "{origin}: [refine] needs `seeds` (the seeds of every point it adds, e.g. \
                     seeds = [1]); the seeds it adds next to the contour follow them"
                ));
            }
            file.lattice(origin)?;
        }
        Ok(file)
    }

    /// The axes' keys and coarse values, for `--refine`; every value must be a number.
    pub fn lattice(&self, origin: &str) -> Result<crate::study::refine::Lattice, String> {
        let mut coarse = Vec::new();
        for a in &self.vary {
            let values = a.coarse.as_ref().unwrap_or(&a.values);
            let mut numbers = Vec::new();
            for v in values {
                let x = match v {
                    toml::Value::Integer(i) => *i as f64,
                    toml::Value::Float(f) => *f,
                    other => {
                        return Err(format!(
                            "{origin}: [[vary]] {}: --refine bisects between values, so they \
                             must be numbers (found {other})",
                            a.key
                        ))
                    }
                };
                numbers.push(x);
            }
            coarse.push(numbers);
        }
        Ok(crate::study::refine::Lattice {
            keys: self.vary.iter().map(|a| a.key.trim().to_owned()).collect(),
            coarse,
        })
    }

    /// The coarse grid `swirl sweep --refine` starts from: the grid of [`plan`](Self::plan)
    /// with each axis's `coarse` values.
    /// The seeds of every place at `fidelity`: the quick protocol's own, where it has them.
    pub fn seeds_at(&self, fidelity: Fidelity) -> Vec<u64> {
        match (fidelity, &self.quick.seeds) {
            (Fidelity::Quick, Some(s)) => s.clone(),
            _ => self.seeds.clone(),
        }
    }

    pub fn coarse_plan(&self, fidelity: Fidelity) -> Plan {
        let mut coarse = self.clone();
        for a in &mut coarse.vary {
            if let Some(c) = a.coarse.take() {
                a.values = c;
            }
            a.quick = None;
        }
        coarse.plan(fidelity)
    }

    /// How far this file's refinement (`spec`, on `lattice`) has come, replayed from its
    /// folder's finished `rows` run at `fidelity`: the rounds `swirl sweep --refine` plans from
    /// them ([`crate::study::refine::progress`]), whatever order they finished in.
    pub fn refinement_progress<'a>(
        &self,
        spec: &crate::study::refine::RefineSpec,
        lattice: &crate::study::refine::Lattice,
        fidelity: Fidelity,
        rows: impl IntoIterator<Item = &'a ResultRow>,
    ) -> crate::study::refine::Progress {
        use crate::study::refine::{place_of, progress, Sample};
        let coarse = self
            .coarse_plan(fidelity)
            .points
            .iter()
            .filter_map(|p| place_of(p, lattice))
            .collect();
        let samples: Vec<Sample> = rows
            .into_iter()
            .filter_map(|r| Sample::of_row(spec, lattice, r))
            .collect();
        progress(spec, lattice, &self.seeds_at(fidelity), coarse, &samples)
    }

    /// The grid at `fidelity`: the protocol settings, then the file's `[set]`, then each
    /// point's values.
    pub fn plan(&self, fidelity: Fidelity) -> Plan {
        let mut common = fidelity_sets(fidelity, &self.quick);
        for (key, value) in &self.set {
            common.push(format!("{key}={}", value_text(value)));
        }
        let mut axes: Vec<Vec<Vec<String>>> = Vec::new();
        if !self.points.is_empty() {
            axes.push(
                self.points
                    .iter()
                    .map(|t| {
                        t.iter()
                            .map(|(k, v)| format!("{k}={}", value_text(v)))
                            .collect()
                    })
                    .collect(),
            );
        }
        for a in &self.vary {
            let values = match (fidelity, &a.quick) {
                (Fidelity::Quick, Some(q)) => q,
                _ => &a.values,
            };
            axes.push(
                values
                    .iter()
                    .map(|v| vec![format!("{}={}", a.key.trim(), value_text(v))])
                    .collect(),
            );
        }
        let seeds = match (fidelity, &self.quick.seeds) {
            (Fidelity::Quick, Some(s)) => s.clone(),
            _ => self.seeds.clone(),
        };
        Plan::grid(&self.title, fidelity, common, &axes, &seeds)
    }
}

/// The `--set` items a fidelity adds before everything else.
pub fn fidelity_sets(fidelity: Fidelity, quick: &QuickProtocol) -> Vec<String> {
    match fidelity {
        Fidelity::Paper => vec![
            "protocol.cycles=100".into(),
            "protocol.average_fraction=0.8".into(),
            "numerics.steps_per_contact=50".into(),
        ],
        Fidelity::Quick => vec![
            format!("protocol.cycles={}", quick.cycles),
            format!("protocol.average_fraction={}", quick.average_fraction),
            "numerics.steps_per_contact=50".into(),
        ],
        Fidelity::AsGiven => Vec::new(),
    }
}

/// A TOML value as `--set` reads it back (strings quoted, numbers and arrays as written).
fn value_text(value: &toml::Value) -> String {
    value.to_string()
}

/// One state point of a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Position in the full grid (0-based): shards and merges order rows by it.
    pub index: usize,
    /// Folder name under `points/`, from the varied values and the seed.
    pub name: String,
    /// Everything given to the configuration, in order (common settings first).
    pub sets: Vec<String>,
    /// How many of the last `sets` are the point's own values (the rest are common).
    pub own: usize,
}

impl Point {
    /// The point at `index` of a grid, with the `common` settings and its `own` values; its
    /// folder name is made of its own values.
    pub fn new(index: usize, common: &[String], own: Vec<String>) -> Point {
        let name: String = own
            .join("_")
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "=.-_".contains(c) {
                    c
                } else {
                    '-'
                }
            })
            .collect();
        let mut sets = common.to_vec();
        let count = own.len();
        sets.extend(own);
        Point {
            own: count,
            index,
            name: if name.is_empty() {
                "default".into()
            } else {
                name
            },
            sets,
        }
    }

    /// The settings every point of its grid shares.
    pub fn common_sets(&self) -> &[String] {
        &self.sets[..self.sets.len() - self.own]
    }

    pub fn own_sets(&self) -> &[String] {
        &self.sets[self.sets.len() - self.own..]
    }
}

/// The whole grid of a sweep: what `plan.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub title: String,
    pub fidelity: Fidelity,
    pub points: Vec<Point>,
}

impl Plan {
    /// Every combination of the axes' options (the first axis varies slowest), then seeds.
    /// An option is one or more `key=value` settings.
    pub fn grid(
        title: &str,
        fidelity: Fidelity,
        common: Vec<String>,
        axes: &[Vec<Vec<String>>],
        seeds: &[u64],
    ) -> Plan {
        let mut varied: Vec<Vec<String>> = vec![Vec::new()];
        let seed_axis: Vec<Vec<String>> = seeds.iter().map(|s| vec![format!("seed={s}")]).collect();
        let all_axes = axes.iter().chain((!seeds.is_empty()).then_some(&seed_axis));
        for options in all_axes {
            varied = varied
                .into_iter()
                .flat_map(|p| {
                    options.iter().map(move |o| {
                        let mut q = p.clone();
                        q.extend(o.iter().cloned());
                        q
                    })
                })
                .collect();
        }
        let points = varied
            .into_iter()
            .enumerate()
            .map(|(index, v)| Point::new(index, &common, v))
            .collect();
        Plan {
            title: title.to_owned(),
            fidelity,
            points,
        }
    }

    /// The points of shard `shard` (every `n`th point, starting at `k − 1`).
    /// Add `extra` settings to every point after the common ones (the fidelity's and the
    /// file's), before the point's own values.
    pub fn insert_common(&mut self, extra: &[String]) {
        for p in &mut self.points {
            let at = p.sets.len() - p.own;
            for (k, e) in extra.iter().enumerate() {
                p.sets.insert(at + k, e.clone());
            }
        }
    }

    pub fn shard(&self, shard: Shard) -> Vec<&Point> {
        self.points
            .iter()
            .filter(|p| p.index % shard.count == shard.number - 1)
            .collect()
    }

    /// A short digest of the plan: shards of one sweep carry the same one.
    pub fn digest(&self) -> String {
        use sha2::{Digest, Sha256};
        let json = serde_json::to_string(self).expect("plans serialise");
        let hash = Sha256::digest(json.as_bytes());
        hash.iter().take(8).fold(String::new(), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
    }
}

/// One slice of a grid: `--shard K/N`, 1 ≤ K ≤ N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub number: usize,
    pub count: usize,
}

impl Shard {
    pub fn parse(text: &str) -> Result<Shard, String> {
        let err = || format!("--shard {text}: expected K/N with 1 ≤ K ≤ N, e.g. --shard 2/8");
        let (k, n) = text.split_once('/').ok_or_else(err)?;
        let number: usize = k.trim().parse().map_err(|_| err())?;
        let count: usize = n.trim().parse().map_err(|_| err())?;
        if number == 0 || count == 0 || number > count {
            return Err(err());
        }
        Ok(Shard { number, count })
    }

    /// The results file of this shard.
    pub fn file_name(&self) -> String {
        format!("results-shard-{}-of-{}.csv", self.number, self.count)
    }
}

/// One row of `results.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultRow {
    pub index: usize,
    pub point: String,
    pub period: f64,
    pub amplitude: f64,
    pub gamma_b: f64,
    pub disks: usize,
    pub filling_fraction: f64,
    pub wet: bool,
    pub seed: u64,
    pub fidelity: String,
    pub cycles: u64,
    pub averaged_cycles: u64,
    pub f_hex: f64,
    pub f_hex_se: Option<f64>,
    pub f_sq: f64,
    pub f_sq_se: Option<f64>,
    pub steps: u64,
    pub wall_seconds: f64,
    pub checksum: String,
}

pub const RESULTS_HEADER: &str = "index,point,P,A,gamma_b,N,filling_fraction,wet,seed,fidelity,\
cycles,averaged_cycles,f_hex,f_hex_se,f_sq,f_sq_se,steps,wall_seconds,checksum";

impl ResultRow {
    pub fn new(point: &Point, fidelity: Fidelity, s: &RunSummary) -> ResultRow {
        let c: &Config = &s.config;
        ResultRow {
            index: point.index,
            point: point.name.clone(),
            period: c.drive.period,
            amplitude: c.drive.amplitude,
            gamma_b: c.bottom.damping,
            disks: c.system.disks,
            filling_fraction: c.filling_fraction(),
            wet: c.capillary.wet,
            seed: c.seed,
            fidelity: fidelity.name().into(),
            cycles: s.cycles,
            averaged_cycles: s.averaged_cycles,
            f_hex: s.f_hex.mean,
            f_hex_se: s.f_hex.standard_error,
            f_sq: s.f_sq.mean,
            f_sq_se: s.f_sq.standard_error,
            steps: s.steps,
            wall_seconds: s.wall_time_seconds,
            checksum: s.checksum.clone(),
        }
    }

    /// The row without what depends on the machine (the wall time): rows of the same point
    /// computed anywhere are equal in this.
    pub fn physics(&self) -> ResultRow {
        ResultRow {
            wall_seconds: 0.0,
            ..self.clone()
        }
    }

    /// The value of a plot key: `P`, `A`, `gamma_b`, `N`, `filling_fraction`, `seed`, `wet`,
    /// `f_hex`, `f_sq`.
    pub fn get(&self, key: &str) -> Option<f64> {
        let key = crate::config::symbol(key).map_or(key, |s| s.key);
        Some(match key {
            "drive.period" => self.period,
            "drive.amplitude" => self.amplitude,
            "bottom.damping" => self.gamma_b,
            "system.disks" => self.disks as f64,
            "filling_fraction" | "f_f" => self.filling_fraction,
            "seed" => self.seed as f64,
            "capillary.wet" => f64::from(u8::from(self.wet)),
            "f_hex" => self.f_hex,
            "f_sq" => self.f_sq,
            "f_ordered" => self.f_hex + self.f_sq,
            _ => return None,
        })
    }

    pub fn standard_error(&self, quantity: &str) -> Option<f64> {
        match quantity {
            "f_hex" => self.f_hex_se,
            "f_sq" => self.f_sq_se,
            _ => None,
        }
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

/// `results.csv`: a header and one row per point, in grid order. Numbers are written in
/// their shortest exact form, so a merge reproduces a local sweep's file.
pub fn results_csv(rows: &[ResultRow]) -> String {
    let mut text = String::from(RESULTS_HEADER);
    text.push('\n');
    for r in rows {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.index,
            r.point,
            r.period,
            r.amplitude,
            r.gamma_b,
            r.disks,
            r.filling_fraction,
            r.wet,
            r.seed,
            r.fidelity,
            r.cycles,
            r.averaged_cycles,
            r.f_hex,
            opt(r.f_hex_se),
            r.f_sq,
            opt(r.f_sq_se),
            r.steps,
            r.wall_seconds,
            r.checksum
        );
    }
    text
}

/// Read `results.csv` (or a shard's file) back; an error names the line.
pub fn parse_results(text: &str, origin: &str) -> Result<Vec<ResultRow>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == RESULTS_HEADER => {}
        _ => {
            return Err(format!(
                "{origin}:1: not a swirl results file (expected the header `{RESULTS_HEADER}`)"
            ))
        }
    }
    let mut rows = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let at = |what: &str| format!("{origin}:{}: {what}", i + 1);
        if f.len() != 19 {
            return Err(at(&format!("expected 19 fields, found {}", f.len())));
        }
        fn num<T: std::str::FromStr>(
            s: &str,
            name: &str,
            at: &dyn Fn(&str) -> String,
        ) -> Result<T, String> {
            s.parse()
                .map_err(|_| at(&format!("{name} `{s}` is not a number")))
        }
        let se = |s: &str, name: &str| -> Result<Option<f64>, String> {
            if s.is_empty() {
                Ok(None)
            } else {
                num(s, name, &at).map(Some)
            }
        };
        rows.push(ResultRow {
            index: num(f[0], "index", &at)?,
            point: f[1].to_owned(),
            period: num(f[2], "P", &at)?,
            amplitude: num(f[3], "A", &at)?,
            gamma_b: num(f[4], "gamma_b", &at)?,
            disks: num(f[5], "N", &at)?,
            filling_fraction: num(f[6], "filling_fraction", &at)?,
            wet: f[7]
                .parse()
                .map_err(|_| at(&format!("wet `{}` is not true or false", f[7])))?,
            seed: num(f[8], "seed", &at)?,
            fidelity: f[9].to_owned(),
            cycles: num(f[10], "cycles", &at)?,
            averaged_cycles: num(f[11], "averaged_cycles", &at)?,
            f_hex: num(f[12], "f_hex", &at)?,
            f_hex_se: se(f[13], "f_hex_se")?,
            f_sq: num(f[14], "f_sq", &at)?,
            f_sq_se: se(f[15], "f_sq_se")?,
            steps: num(f[16], "steps", &at)?,
            wall_seconds: num(f[17], "wall_seconds", &at)?,
            checksum: f[18].to_owned(),
        });
    }
    Ok(rows)
}

/// Join rows from several files into one table in grid order. The same point twice is kept
/// once if its physics agrees and is an error if it does not (two different sweeps).
pub fn merge_rows(sources: Vec<(String, Vec<ResultRow>)>) -> Result<Vec<ResultRow>, String> {
    let mut by_index: BTreeMap<usize, (String, ResultRow)> = BTreeMap::new();
    for (origin, rows) in sources {
        for row in rows {
            match by_index.get(&row.index) {
                Some((first, kept)) if kept.physics() != row.physics() => {
                    return Err(format!(
                        "point {} ({}) differs between {first} and {origin}: are they shards \
                         of the same sweep?",
                        row.index, row.point
                    ))
                }
                Some(_) => {}
                None => {
                    by_index.insert(row.index, (origin.clone(), row));
                }
            }
        }
    }
    Ok(by_index.into_values().map(|(_, r)| r).collect())
}

/// Whether two configurations differ at most in the classification (`[order]`) and the
/// overlap limit of the health check (`numerics.max_overlap`), neither of which acts on the
/// dynamics. A run of one stands for a run of the other only where it also passed the
/// other's health limits ([`passed_health_of`]).
pub fn same_dynamics(a: &Config, b: &Config) -> bool {
    let mut a = a.clone();
    a.order = b.order.clone();
    a.numerics.max_overlap = b.numerics.max_overlap;
    a == *b
}

/// Whether a run whose largest overlaps were those of `extremes` passed every step of the
/// health check of `config`, so that it would have run the same to its end under `config`.
pub fn passed_health_of(config: &Config, extremes: &crate::protocol::run::Extremes) -> bool {
    crate::protocol::health::HealthLimits::of_config(config)
        .admit(extremes.max_pair_overlap, extremes.max_wall_overlap)
}

/// What a finished point's classification can be redone from.
pub enum OrderSource<'a> {
    /// The text of its `frames.txt`: any rule.
    Frames(&'a str),
    /// Its order record: the rules it reads exactly (its cutoff, boundaries on its cells).
    Record(&'a crate::analysis::record::OrderRecord),
}

/// A finished point's summary for the classification of `config`, from the frames or the
/// order record its run kept: the trajectory does not depend on the classifier, so a change
/// of `[order]` needs no new run. `None` unless `config` differs from the run's only in
/// `[order]` and the source covers the whole averaging window (and, for a record, reads the
/// rule exactly).
pub fn reclassify(
    summary: &RunSummary,
    config: &Config,
    source: OrderSource,
) -> Option<RunSummary> {
    use crate::analysis::record::fractions_of_frames;
    if !same_dynamics(&summary.config, config) || !passed_health_of(config, &summary.extremes) {
        return None;
    }
    let per_cycle = config.protocol.samples_per_cycle as usize;
    let samples = summary.averaged_cycles as usize * per_cycle;
    let first = summary.steps - summary.averaged_cycles * summary.steps_per_cycle;
    let (f_hex, f_sq) = match source {
        OrderSource::Frames(text) => {
            let frames = crate::io::frames::parse_frames(text);
            if frames.len() != samples
                || frames.first().is_none_or(|f| f.0 <= first)
                || frames.last()?.0 != summary.steps
            {
                return None;
            }
            fractions_of_frames(&frames, &config.order, per_cycle).ok()?
        }
        OrderSource::Record(record) => {
            let exact = record.refuses(&config.order).is_none()
                && record.largest_error(&config.order) == 0.0;
            if !exact
                || record.samples() != samples
                || record.steps.first().is_none_or(|&s| s <= first)
                || record.steps.last() != Some(&summary.steps)
            {
                return None;
            }
            record.fractions(&config.order)
        }
    };
    Some(RunSummary {
        config: config.clone(),
        f_hex,
        f_sq,
        classified_from_frames: true,
        ..summary.clone()
    })
}

/// Particle-steps of a point: the cost measure of a sweep.
pub fn particle_steps(config: &Config) -> f64 {
    config.protocol.cycles as f64 * config.steps_per_cycle() as f64 * config.system.disks as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_grid() {
        let axis = |k: &str, vs: &[&str]| -> Vec<Vec<String>> {
            vs.iter().map(|v| vec![format!("{k}={v}")]).collect()
        };
        let axes = vec![axis("A", &["1", "2", "3"]), axis("P", &["10", "20"])];
        let plan = Plan::grid("t", Fidelity::AsGiven, vec![], &axes, &[1, 2]);
        assert_eq!(plan.points.len(), 12);
        assert_eq!(plan.points[0].name, "A=1_P=10_seed=1");
        assert_eq!(plan.points[11].name, "A=3_P=20_seed=2");
        let mut seen: Vec<usize> = (1..=5)
            .flat_map(|k| {
                plan.shard(Shard {
                    number: k,
                    count: 5,
                })
                .into_iter()
                .map(|p| p.index)
                .collect::<Vec<_>>()
            })
            .collect();
        seen.sort();
        assert_eq!(seen, (0..12).collect::<Vec<_>>());
    }

    #[test]
    fn shard_syntax_errors_name_the_argument() {
        for bad in ["0/3", "4/3", "x/2", "3", "1/0"] {
            assert!(Shard::parse(bad).unwrap_err().contains("--shard"), "{bad}");
        }
        assert_eq!(
            Shard::parse("2/8").unwrap(),
            Shard {
                number: 2,
                count: 8
            }
        );
    }

    #[test]
    fn results_round_trip_exactly() {
        let row = ResultRow {
            index: 3,
            point: "P=80_seed=2".into(),
            period: 80.0,
            amplitude: 6.0,
            gamma_b: 0.1,
            disks: 250,
            filling_fraction: 0.41649312786339027,
            wet: false,
            seed: 2,
            fidelity: "quick".into(),
            cycles: 10,
            averaged_cycles: 5,
            f_hex: 0.1 + 0.2,
            f_hex_se: Some(1.0 / 3.0),
            f_sq: 0.05,
            f_sq_se: None,
            steps: 123,
            wall_seconds: 1.5,
            checksum: "abc".into(),
        };
        let text = results_csv(std::slice::from_ref(&row));
        assert_eq!(parse_results(&text, "r").unwrap(), vec![row]);
        let err = parse_results("index,nope\n", "r.csv").unwrap_err();
        assert!(err.starts_with("r.csv:1:"), "{err}");
    }
}
