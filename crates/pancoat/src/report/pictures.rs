//! The report's pictures: the tablet's cap and band, the bed coloured by
//! coating at a few times (Fig. 5), and the average tablet's thickness.

use std::fmt::Write as _;

use anyhow::Result;
use glam::DVec3;
use pancoat_geometry::{Surface, Tablet};

use super::figure::{escape, image_figure, label, Figure};
use super::render::{
    coating_colour, perceptual_colour, render, tag_colour, Camera, ColouredTriangle,
};
use super::{PanSection, ReportInput};

fn tablet_triangles(tablet: &Tablet, colour: impl Fn(usize) -> [u8; 3]) -> Vec<ColouredTriangle> {
    (0..tablet.mesh.triangle_count())
        .map(|t| ColouredTriangle {
            corners: tablet.mesh.corners(t),
            colour: colour(t),
        })
        .collect()
}

fn tablet_views() -> [(&'static str, Camera); 2] {
    let oblique = Camera {
        view: DVec3::new(-0.5, -0.8, -1.0),
        up: DVec3::Z,
    };
    let side = Camera {
        view: DVec3::new(0.0, -1.0, -0.15),
        up: DVec3::Z,
    };
    [("from above", oblique), ("from the side", side)]
}

pub(super) fn tablet_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let triangles = tablet_triangles(input.tablet, |t| {
        tag_colour(input.tablet.mesh.tags[t] == Surface::Cap)
    });
    let mut uris = Vec::new();
    for (name, camera) in tablet_views() {
        uris.push((
            name.to_string(),
            render(&triangles, camera, 320).to_data_uri()?,
        ));
    }
    let areas = input.tablet.areas();
    let caption = format!(
        "The {} tablet: cap (red) {:.2} mm2, band (blue) {:.2} mm2, beta = {:.4}; {} triangles, a clump of {} spheres.",
        escape(&input.tablet.name),
        areas.cap_m2 * 1e6,
        areas.band_m2 * 1e6,
        areas.cap_band_ratio(),
        input.tablet.mesh.triangle_count(),
        input.tablet.clump.spheres.len()
    );
    Ok(image_figure("The tablet", &caption, &uris))
}

pub(super) fn bed_figure(input: &ReportInput<'_>, setup_index: usize) -> Result<Figure> {
    let setup = &input.results.coating.setups[setup_index];
    let direction = setup.setup.geometry().direction;
    let camera = Camera {
        view: direction,
        up: direction.cross(DVec3::Z).normalize_or(DVec3::Y),
    };
    let per_tablet = input.tablet.mesh.triangle_count();
    let scale = input
        .snapshots
        .last()
        .and_then(|s| s.thickness_m.get(setup_index))
        .map(|h| h.iter().copied().fold(0.0, f64::max))
        .unwrap_or(0.0)
        .max(f64::MIN_POSITIVE);
    let mut uris = Vec::new();
    for snapshot in input.snapshots {
        let Some(thickness) = snapshot.thickness_m.get(setup_index) else {
            continue;
        };
        let mut triangles = Vec::with_capacity(snapshot.poses.len() * per_tablet);
        for (i, pose) in snapshot.poses.iter().enumerate() {
            for t in 0..per_tablet {
                let corners = input
                    .tablet
                    .mesh
                    .corners(t)
                    .map(|c| pose.transform_point(c));
                let h = thickness.get(i * per_tablet + t).copied().unwrap_or(0.0);
                triangles.push(ColouredTriangle {
                    corners,
                    colour: coating_colour((h / scale).sqrt()),
                });
            }
        }
        let uri = render(&triangles, camera, 360).to_data_uri()?;
        uris.push((format!("t = {:.2} s", snapshot.time_s), uri));
    }
    let caption = format!(
        "The bed seen along the spray direction at {}, coloured by coating thickness (darker blue = thicker; \
         square-root scale, normalised to the thickest triangle at the last time shown), as the study's Fig. 5.",
        label(setup)
    );
    Ok(image_figure(
        &format!("Fig. 5: the bed at {}", label(setup)),
        &caption,
        &uris,
    ))
}

pub(super) fn average_tablet_figure(input: &ReportInput<'_>) -> Result<Figure> {
    let mut uris = Vec::new();
    let mut ranges = Vec::new();
    for setup in &input.results.coating.setups {
        let average = &setup.average_tablet;
        let h = &average.thickness_m;
        if h.len() != input.tablet.mesh.triangle_count() {
            continue;
        }
        // Eq. 8: the area-weighted mean thickness of the average tablet.
        let area: f64 = average.area_m2.iter().sum();
        let mean = h
            .iter()
            .zip(&average.area_m2)
            .map(|(h, a)| h * a)
            .sum::<f64>()
            / area.max(f64::MIN_POSITIVE);
        let (lo, hi) = h
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let span = (hi - lo).max(f64::MIN_POSITIVE);
        let triangles = tablet_triangles(input.tablet, |t| perceptual_colour((h[t] - lo) / span));
        for (name, camera) in tablet_views() {
            uris.push((
                format!("{} {name}", label(setup)),
                render(&triangles, camera, 260).to_data_uri()?,
            ));
        }
        ranges.push(format!(
            "{}: {:.3} (purple) to {:.3} (yellow) times the mean, {:.3e} m",
            label(setup),
            lo / mean.max(f64::MIN_POSITIVE),
            hi / mean.max(f64::MIN_POSITIVE),
            mean
        ));
    }
    let caption = format!(
        "Coating thickness on the average tablet (Eq. 19), as the study's Fig. 6: each set-up's \
         map spans its own range, from its thinnest triangle (dark purple) to its thickest \
         (yellow), on a perceptual scale (viridis); {}.",
        ranges.join("; ")
    );
    Ok(image_figure("Fig. 6: the average tablet", &caption, &uris))
}

/// The bed in the pan at each snapshot, seen along the axis from +z (the
/// pan turns anticlockwise): the walls' section at mid-length, turned by the
/// pan's angle at that time (baffles where they are then), and every
/// tablet's centre.
pub(super) fn pan_figure(input: &ReportInput<'_>, pan: &PanSection) -> Figure {
    let mut body = String::from("<div class=\"row\">");
    for snapshot in input.snapshots {
        let angle = pan.omega_rad_s * snapshot.time_s;
        let svg = pan_section_svg(pan, angle, snapshot.poses.iter().map(|p| p.position));
        let _ = write!(
            body,
            "<div class=\"pic\">{svg}<div>t = {:.2} s</div></div>",
            snapshot.time_s
        );
    }
    body.push_str("</div>");
    let walls = if pan.outline_m.is_empty() {
        "the exact cylinder".to_string()
    } else {
        format!(
            "the mesh walls' section at mid-length ({} pieces)",
            pan.outline_m.len()
        )
    };
    Figure {
        title: "The bed in the pan".into(),
        caption: format!(
            "The pan seen along its axis (it turns anticlockwise, lifting the bed on the right), \
             {walls}, turned as far as the pan had turned at each time, and the tablets' centres \
             (grey)."
        ),
        body,
    }
}

/// One SVG drawing of [`pan_figure`], 240 px square, in mm.
fn pan_section_svg(
    pan: &PanSection,
    angle_rad: f64,
    centres: impl Iterator<Item = DVec3>,
) -> String {
    let r_mm = pan.radius_m * 1e3;
    let half = 1.08 * r_mm;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"240\" height=\"240\" \
         viewBox=\"{:.2} {:.2} {:.2} {:.2}\"><g class=\"pan\" fill=\"none\" stroke=\"#333\" stroke-width=\"{:.3}\">",
        -half,
        -half,
        2.0 * half,
        2.0 * half,
        0.012 * r_mm
    );
    // SVG's y runs down: draw (x, -y).
    if pan.outline_m.is_empty() {
        let _ = write!(svg, "<circle cx=\"0\" cy=\"0\" r=\"{r_mm:.3}\"/>");
    } else {
        let (sin, cos) = angle_rad.sin_cos();
        let turn = |p: glam::DVec2| {
            let q = glam::DVec2::new(cos * p.x - sin * p.y, sin * p.x + cos * p.y) * 1e3;
            (q.x, -q.y)
        };
        let mut path = String::new();
        for [p, q] in &pan.outline_m {
            let ((x0, y0), (x1, y1)) = (turn(*p), turn(*q));
            let _ = write!(path, "M{x0:.3} {y0:.3}L{x1:.3} {y1:.3}");
        }
        let _ = write!(svg, "<path d=\"{path}\"/>");
    }
    svg.push_str("</g><g class=\"tablets\" fill=\"#888\">");
    let dot = 0.025 * r_mm;
    for c in centres {
        let _ = write!(
            svg,
            "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{dot:.2}\"/>",
            c.x * 1e3,
            -c.y * 1e3
        );
    }
    svg.push_str("</g></svg>");
    svg
}
