//! Extended XYZ snapshots, as OVITO and ASE read and write them.

use crate::analysis::order::{DiskOrder, OrderClass};
use crate::config::Frame;
use crate::engine::state::World;
use crate::Vec2;
use std::fmt::Write as _;

/// Disks read from an XYZ file: positions always, velocities and spins where the file has
/// them.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotDisks {
    pub positions: Vec<Vec2>,
    pub velocities: Option<Vec<Vec2>>,
    pub spins: Option<Vec<f64>>,
    /// The container's centre and radius, when the comment line gives both
    /// (`container_centre="x y" container_radius=R`, as swirl writes them).
    pub container: Option<(Vec2, f64)>,
}

/// An XYZ file that cannot be read, with the line at fault (1-based).
#[derive(Debug, Clone, PartialEq)]
pub struct XyzError {
    pub line: usize,
    pub message: String,
}

impl std::fmt::Display for XyzError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for XyzError {}

/// The integer code of a class in the `class` column (OVITO colours by it).
pub fn class_code(class: OrderClass) -> u8 {
    match class {
        OrderClass::Disordered => 0,
        OrderClass::Hexagonal => 1,
        OrderClass::Square => 2,
    }
}

/// The units of every number of a frame, as its comment line's `units` key gives them.
pub const UNITS: &str =
    "length σ, mass m, time t0 = sqrt(σ/g), velocity sqrt(gσ), spin 1/t0 (σ = m = g = 1)";

/// The `Properties` key of every frame swirl writes, named so that both OVITO and ASE read
/// it right: `pos`; `velo` (3 components: OVITO's Velocity); `momenta` and `masses` (ASE
/// derives `get_velocities()` from them and ignores `velo`); `omega`, the angular velocity as
/// a 3-vector with the spin in z (OVITO's Angular Velocity); `radius` (OVITO draws the disks
/// at their size); then swirl's own `q6`, `neighbors` and `class` (an integer OVITO can
/// colour by, see [`class_code`]).
pub const PROPERTIES: &str = "species:S:1:id:I:1:pos:R:3:velo:R:3:momenta:R:3:omega:R:3:\
radius:R:1:masses:R:1:q6:R:1:neighbors:I:1:class:I:1";

/// The extended XYZ text of a frame: one line per disk with species `X` (a dummy element),
/// id, position, velocity and momentum (z = 0), angular velocity (0, 0, spin), radius, mass,
/// q6, neighbour count and class code. The comment line carries the time, the cycle `t/P`,
/// the step, the container's centre and radius, and the meaning of the class codes.
///
/// `frame` says whether positions and velocities are the lab frame's or relative to the
/// container's centre and velocity; the comment line says which (`frame=lab`) and gives the
/// container's lab-frame centre and velocity either way, and the units (σ = m = g = 1).
pub fn write_frame(world: &World, orders: &[DiskOrder], frame: Frame) -> String {
    let d = &world.disks;
    let t = world.time();
    let (c, v_c) = world.container.motion(t);
    let (shift, drift) = match frame {
        Frame::Lab => (Vec2::zeros(), Vec2::zeros()),
        Frame::Container => (c, v_c),
    };
    let mut s = String::with_capacity(160 * (d.len() + 2));
    let _ = writeln!(s, "{}", d.len());
    let _ = writeln!(
        s,
        "Properties={PROPERTIES} Time={t:.10} cycle={:.6} step={} frame={} \
         container_centre=\"{:.12} {:.12}\" container_velocity=\"{:.12e} {:.12e}\" \
         container_radius={} class_codes=\"0=disordered 1=hexagonal 2=square\" \
         units=\"{UNITS}\" pbc=\"F F F\"",
        world.cycles(),
        world.step,
        frame.name(),
        c.x,
        c.y,
        v_c.x,
        v_c.y,
        world.container.radius
    );
    for (i, o) in orders.iter().enumerate().take(d.len()) {
        let (r, v) = (d.position[i] - shift, d.velocity[i] - drift);
        let _ = writeln!(
            s,
            "X {} {:.12} {:.12} 0 {:.12e} {:.12e} 0 {:.12e} {:.12e} 0 0 0 {:.12e} {} {} {:.8} {} {}",
            i + 1,
            r.x,
            r.y,
            v.x,
            v.y,
            d.mass[i] * v.x,
            d.mass[i] * v.y,
            d.spin[i],
            0.5 * d.diameter[i],
            d.mass[i],
            o.q6,
            o.neighbors,
            class_code(o.class)
        );
    }
    s
}

/// A column group of the `Properties` key: name, type letter, number of columns.
#[derive(Debug, Clone)]
struct Property {
    name: String,
    kind: char,
    count: usize,
}

/// Read the first frame of an XYZ or extended XYZ file. Positions may have two or three
/// components (z is ignored), a `Lattice` and any other comment keys are ignored, extra
/// columns may come in any order, and a plain XYZ file (`species x y [z]`, no
/// `Properties`) is accepted.
pub fn read_frame(text: &str) -> Result<SnapshotDisks, XyzError> {
    let mut lines = text.lines();
    let err = |line: usize, message: String| XyzError { line, message };
    let first = lines.next().ok_or_else(|| err(1, "empty file".into()))?;
    let n: usize = first.trim().parse().map_err(|_| {
        err(
            1,
            format!("expected the number of disks, found `{}`", first.trim()),
        )
    })?;
    if n == 0 {
        return Err(err(1, "the frame holds no disks".into()));
    }
    let comment = lines
        .next()
        .ok_or_else(|| err(2, "missing comment line".into()))?;
    let properties = match comment_value(comment, "Properties") {
        Some(spec) => Some(parse_properties(&spec).map_err(|m| err(2, m))?),
        None => None,
    };

    let mut positions = Vec::with_capacity(n);
    let mut velocities = Vec::with_capacity(n);
    let mut spins = Vec::with_capacity(n);
    let layout = properties
        .as_ref()
        .map(|p| Layout::new(p))
        .transpose()
        .map_err(|m| err(2, m))?;
    for k in 0..n {
        let line_no = k + 3;
        let line = lines
            .next()
            .ok_or_else(|| err(line_no, format!("file ends after {k} of {n} disks")))?;
        let tokens: Vec<&str> = line.split_whitespace().collect();
        let number = |idx: usize| -> Result<f64, XyzError> {
            let tok = tokens
                .get(idx)
                .ok_or_else(|| err(line_no, format!("missing column {}", idx + 1)))?;
            let v: f64 = tok.parse().map_err(|_| {
                err(
                    line_no,
                    format!("column {}: `{tok}` is not a number", idx + 1),
                )
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(err(
                    line_no,
                    format!("column {}: `{tok}` is not finite", idx + 1),
                ))
            }
        };
        match &layout {
            Some(l) => {
                if tokens.len() != l.columns {
                    return Err(err(
                        line_no,
                        format!(
                            "expected {} columns (Properties), found {}",
                            l.columns,
                            tokens.len()
                        ),
                    ));
                }
                positions.push(Vec2::new(number(l.pos)?, number(l.pos + 1)?));
                if let Some(v) = l.velocity {
                    velocities.push(Vec2::new(number(v)?, number(v + 1)?));
                } else if let (Some(p), Some(m)) = (l.momenta, l.masses) {
                    // As ASE writes them: velocity = momentum / mass.
                    let mass = number(m)?;
                    if mass <= 0.0 {
                        return Err(err(line_no, format!("masses: {mass} is not positive")));
                    }
                    velocities.push(Vec2::new(number(p)? / mass, number(p + 1)? / mass));
                }
                if let Some(w) = l.spin {
                    spins.push(number(w)?);
                }
            }
            None => {
                // Plain XYZ: `species x y [z]`, or bare `x y [z]`.
                let start = usize::from(tokens.first().is_some_and(|t| t.parse::<f64>().is_err()));
                let coords = tokens.len().saturating_sub(start);
                if !(2..=3).contains(&coords) {
                    return Err(err(
                        line_no,
                        format!("expected `species x y [z]`, found {} columns", tokens.len()),
                    ));
                }
                positions.push(Vec2::new(number(start)?, number(start + 1)?));
            }
        }
    }
    let has_velocity = layout
        .as_ref()
        .is_some_and(|l| l.velocity.is_some() || (l.momenta.is_some() && l.masses.is_some()));
    let has_spin = layout.as_ref().is_some_and(|l| l.spin.is_some());
    let container = container_of(comment);
    // A container-frame file is read back into the lab frame the dynamics runs in.
    match comment_value(comment, "frame").as_deref() {
        None | Some("lab") => {}
        Some("container") => {
            let centre = container.map(|(c, _)| c).ok_or_else(|| {
                err(
                    2,
                    "frame=container needs container_centre and container_radius".into(),
                )
            })?;
            for r in &mut positions {
                *r += centre;
            }
            if has_velocity {
                let v_c = comment_value(comment, "container_velocity")
                    .and_then(|v| {
                        let xy: Vec<f64> = v
                            .split_whitespace()
                            .filter_map(|t| t.parse().ok())
                            .collect();
                        (xy.len() == 2).then(|| Vec2::new(xy[0], xy[1]))
                    })
                    .ok_or_else(|| {
                        err(
                            2,
                            "frame=container with velocities needs container_velocity=\"vx vy\""
                                .into(),
                        )
                    })?;
                for v in &mut velocities {
                    *v += v_c;
                }
            }
        }
        Some(other) => {
            return Err(err(
                2,
                format!("frame={other}: expected `lab` or `container`"),
            ))
        }
    }
    Ok(SnapshotDisks {
        positions,
        velocities: has_velocity.then_some(velocities),
        spins: has_spin.then_some(spins),
        container,
    })
}

/// Where the columns we use start.
struct Layout {
    columns: usize,
    pos: usize,
    velocity: Option<usize>,
    momenta: Option<usize>,
    masses: Option<usize>,
    spin: Option<usize>,
}

impl Layout {
    fn new(props: &[Property]) -> Result<Layout, String> {
        let mut col = 0;
        let (mut pos, mut velocity, mut spin) = (None, None, None);
        let (mut momenta, mut masses) = (None, None);
        for p in props {
            let name = p.name.to_ascii_lowercase();
            let real = p.kind == 'R';
            match name.as_str() {
                "pos" | "positions" | "position" if real && (2..=3).contains(&p.count) => {
                    pos = Some(col)
                }
                "velo" | "vel" | "velocity" | "velocities"
                    if real && (2..=3).contains(&p.count) =>
                {
                    velocity = Some(col)
                }
                "momenta" if real && (2..=3).contains(&p.count) => momenta = Some(col),
                "masses" | "mass" if real && p.count == 1 => masses = Some(col),
                // A three-component angular velocity keeps its z component.
                "omega" | "spin" | "angular_velocity" | "angular_velocities" if real => {
                    spin = Some(col + if p.count == 3 { 2 } else { 0 })
                }
                _ => {}
            }
            col += p.count;
        }
        Ok(Layout {
            columns: col,
            pos: pos.ok_or("Properties has no real `pos` column with 2 or 3 components")?,
            velocity,
            momenta,
            masses,
            spin,
        })
    }
}

fn parse_properties(spec: &str) -> Result<Vec<Property>, String> {
    let parts: Vec<&str> = spec.split(':').collect();
    if !parts.len().is_multiple_of(3) || parts.is_empty() {
        return Err(format!(
            "Properties `{spec}` is not a list of name:type:count"
        ));
    }
    parts
        .chunks(3)
        .map(|c| {
            let kind = match c[1] {
                "S" | "R" | "I" | "L" => c[1].chars().next().expect("non-empty"),
                other => {
                    return Err(format!(
                        "Properties: unknown column type `{other}` of `{}`",
                        c[0]
                    ))
                }
            };
            let count: usize =
                c[2].parse().ok().filter(|&n| n >= 1).ok_or_else(|| {
                    format!("Properties: bad column count `{}` of `{}`", c[2], c[0])
                })?;
            Ok(Property {
                name: c[0].to_owned(),
                kind,
                count,
            })
        })
        .collect()
}

/// The value of `key=value` or `key="value with spaces"` in an extended XYZ comment line.
/// `container_centre="x y"` and `container_radius=R` of a comment line, when both parse.
fn container_of(comment: &str) -> Option<(Vec2, f64)> {
    let centre = comment_value(comment, "container_centre")?;
    let mut xy = centre.split_whitespace().map(str::parse::<f64>);
    let (Some(Ok(x)), Some(Ok(y)), None) = (xy.next(), xy.next(), xy.next()) else {
        return None;
    };
    let radius: f64 = comment_value(comment, "container_radius")?.parse().ok()?;
    (x.is_finite() && y.is_finite() && radius.is_finite() && radius > 0.0)
        .then_some((Vec2::new(x, y), radius))
}

fn comment_value(comment: &str, key: &str) -> Option<String> {
    let mut rest = comment.trim();
    while !rest.is_empty() {
        let eq = rest.find('=')?;
        let k = rest[..eq].trim();
        let after = &rest[eq + 1..];
        let (value, remainder) = if let Some(stripped) = after.strip_prefix('"') {
            let end = stripped.find('"')?;
            (&stripped[..end], &stripped[end + 1..])
        } else {
            let end = after.find(char::is_whitespace).unwrap_or(after.len());
            (&after[..end], &after[end..])
        };
        // The key is the last word before `=`.
        let k = k.rsplit(char::is_whitespace).next().unwrap_or(k);
        if k.eq_ignore_ascii_case(key) {
            return Some(value.to_owned());
        }
        rest = remainder.trim_start();
    }
    None
}
