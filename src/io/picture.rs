//! PNG pictures of a frame in the paper's colours: hexagonal green, square red, disordered
//! black, the container's outline drawn.

use crate::analysis::order::{DiskOrder, OrderClass};
use crate::engine::state::World;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// Render the frame as PNG bytes, `size` pixels square, centred on the container.
pub fn render_png(world: &World, orders: &[DiskOrder], size: u32) -> Result<Vec<u8>, String> {
    let mut pixmap = Pixmap::new(size, size).ok_or("cannot allocate the picture")?;
    pixmap.fill(Color::WHITE);
    let radius = world.container.radius;
    let centre = world.container.centre(world.time());
    let half = size as f32 / 2.0;
    let scale = (half * 0.96) / radius as f32;
    let to_pixel = |x: f64, y: f64| -> (f32, f32) {
        (
            half + (x - centre.x) as f32 * scale,
            half - (y - centre.y) as f32 * scale,
        )
    };

    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    let d = &world.disks;
    for (i, order) in orders.iter().enumerate().take(d.len()) {
        let (r, g, b) = match order.class {
            OrderClass::Hexagonal => (0, 160, 60),
            OrderClass::Square => (210, 30, 30),
            OrderClass::Disordered => (20, 20, 20),
        };
        paint.set_color_rgba8(r, g, b, 255);
        let (px, py) = to_pixel(d.position[i].x, d.position[i].y);
        let disk_radius = 0.5 * d.diameter[i] as f32 * scale * 0.95;
        if let Some(path) = PathBuilder::from_circle(px, py, disk_radius) {
            pixmap.fill_path(
                &path,
                &paint,
                FillRule::Winding,
                Transform::identity(),
                None,
            );
        }
    }
    paint.set_color_rgba8(90, 90, 90, 255);
    let stroke = Stroke {
        width: (size as f32 / 400.0).max(1.0),
        ..Stroke::default()
    };
    if let Some(path) = PathBuilder::from_circle(half, half, radius as f32 * scale) {
        pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode PNG: {e}"))
}
