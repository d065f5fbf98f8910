//! `frames.txt`: the disk positions at every sample of a run's averaging window, appended as
//! the run goes, so that the classification can be redone on the same trajectory
//! (`swirl sensitivity`). Each frame is a line `step S disks N` and N lines `x y` (1e-6 σ).
//! A frame cut short by a kill is ignored when read, and a frame written twice (a run
//! continued from a checkpoint repeats the steps after it, bit for bit) is read once.

use crate::engine::state::World;
use crate::Vec2;
use std::fmt::Write as _;

/// One frame as text.
pub fn frame_text(world: &World) -> String {
    let d = &world.disks;
    let mut text = String::with_capacity(24 * (d.len() + 1));
    let _ = writeln!(text, "step {} disks {}", world.step, d.len());
    for p in &d.position {
        let _ = writeln!(text, "{:.6} {:.6}", p.x, p.y);
    }
    text
}

/// The whole frames found in `text`, in step order, each step once.
pub fn parse_frames(text: &str) -> Vec<(u64, Vec<Vec2>)> {
    let mut frames: Vec<(u64, Vec<Vec2>)> = Vec::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let mut words = line.split_whitespace();
        let (Some("step"), Some(step), Some("disks"), Some(n)) =
            (words.next(), words.next(), words.next(), words.next())
        else {
            continue;
        };
        let (Ok(step), Ok(n)) = (step.parse::<u64>(), n.parse::<usize>()) else {
            continue;
        };
        let mut positions = Vec::with_capacity(n);
        while positions.len() < n {
            let Some(l) = lines.peek() else { break };
            if l.starts_with("step") {
                break;
            }
            let l = lines.next().expect("peeked");
            let mut xy = l.split_whitespace().map(str::parse::<f64>);
            match (xy.next(), xy.next()) {
                (Some(Ok(x)), Some(Ok(y))) => positions.push(Vec2::new(x, y)),
                _ => break,
            }
        }
        if positions.len() == n && frames.last().is_none_or(|(s, _)| *s < step) {
            frames.push((step, positions));
        }
    }
    frames
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_and_repeated_frames_are_read_once_and_whole() {
        let text = "step 10 disks 2\n0.5 1\n-2 3.25\nstep 20 disks 2\n1 1\n\
                    step 20 disks 2\n1 1\n2 2\nstep 20 disks 2\n9 9\n9 9\nstep 30 disks 2\n4 4\n";
        let frames = parse_frames(text);
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[0].0, 10);
        assert_eq!(frames[0].1[1], Vec2::new(-2.0, 3.25));
        // The first whole copy of step 20 is kept; the cut frames are dropped.
        assert_eq!(frames[1].1[1], Vec2::new(2.0, 2.0));
    }
}
