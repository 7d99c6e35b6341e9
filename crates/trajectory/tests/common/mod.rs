//! Shared helpers of the trajectory tests: a seeded generator and headers.
#![allow(dead_code)]

use glam::{DQuat, DVec3};
use pancoat_geometry::{Pose, Resolution, TabletShape};
use pancoat_trajectory::{Frame, PanRecord, ShapeRecord, TrajectoryHeader};

/// SplitMix64: a small seeded generator, so the tests are reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
    pub fn vec3(&mut self, scale: f64) -> DVec3 {
        DVec3::new(
            self.range(-scale, scale),
            self.range(-scale, scale),
            self.range(-scale, scale),
        )
    }
    /// A uniformly random unit quaternion (Shoemake).
    pub fn rotation(&mut self) -> DQuat {
        let (u1, u2, u3) = (self.unit(), self.unit(), self.unit());
        pancoat_geometry::uniform_rotation(u1, u2, u3)
    }
    pub fn pose(&mut self, scale: f64) -> Pose {
        Pose {
            position: self.vec3(scale),
            orientation: self.rotation(),
        }
    }
}

/// A coarse flat-faced tablet shape record.
pub fn flat_shape() -> ShapeRecord {
    let shape = TabletShape::study_flat();
    let mesh = shape
        .mesh(Resolution {
            segments: 16,
            rings: 1,
            band_layers: 1,
        })
        .expect("flat mesh");
    ShapeRecord {
        name: "flat".into(),
        shape: Some(shape),
        mesh,
    }
}

pub fn header(tablets: usize) -> TrajectoryHeader {
    TrajectoryHeader {
        pancoat_version: "test".into(),
        config_hash: "abc123".into(),
        seed: 42,
        shapes: vec![flat_shape()],
        tablet_shapes: vec![0; tablets],
        pan: Some(PanRecord {
            radius_m: 0.0358,
            length_m: 0.15,
            speed_rpm: 20.0,
        }),
        frame_interval_s: 0.05,
        source: "test".into(),
    }
}

pub fn random_frames(rng: &mut Rng, tablets: usize, count: usize, velocities: bool) -> Vec<Frame> {
    (0..count)
        .map(|k| Frame {
            time_s: 0.05 * k as f64,
            poses: (0..tablets).map(|_| rng.pose(0.05)).collect(),
            velocities: velocities.then(|| (0..tablets).map(|_| rng.vec3(0.5)).collect()),
            angular_velocities: velocities.then(|| (0..tablets).map(|_| rng.vec3(20.0)).collect()),
        })
        .collect()
}

pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("pancoat-trajectory-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Decodes standard base64 (independent of the library's encoder).
pub fn decode_base64(text: &str) -> Vec<u8> {
    let value = |c: u8| -> u32 {
        match c {
            b'A'..=b'Z' => (c - b'A') as u32,
            b'a'..=b'z' => (c - b'a' + 26) as u32,
            b'0'..=b'9' => (c - b'0' + 52) as u32,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("not base64: {c}"),
        }
    };
    let mut out = Vec::new();
    for chunk in text.as_bytes().chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk
            .iter()
            .map(|&c| if c == b'=' { 0 } else { value(c) })
            .fold(0u32, |acc, v| (acc << 6) | v);
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    out
}

fn u64_at(bytes: &[u8], k: usize) -> u64 {
    u64::from_le_bytes(bytes[8 * k..8 * k + 8].try_into().expect("8 bytes"))
}

/// Inflates VTK's zlib-compressed binary layout (UInt64 header encoded
/// separately from the blocks) and checks the header's sizes.
pub fn decode_vtk_zlib(text: &str) -> Vec<u8> {
    use std::io::Read;
    let first = decode_base64(&text[..32]);
    let blocks = u64_at(&first, 0) as usize;
    let block_size = u64_at(&first, 1) as usize;
    let last = u64_at(&first, 2) as usize;
    let header_chars = (8 * (3 + blocks)).div_ceil(3) * 4;
    let header = decode_base64(&text[..header_chars]);
    let data = decode_base64(&text[header_chars..]);
    let mut out = Vec::new();
    let mut at = 0;
    for k in 0..blocks {
        let size = u64_at(&header, 3 + k) as usize;
        let mut block = Vec::new();
        flate2::read::ZlibDecoder::new(&data[at..at + size])
            .read_to_end(&mut block)
            .expect("zlib block");
        let expected = if k + 1 == blocks && last != 0 {
            last
        } else {
            block_size
        };
        assert_eq!(block.len(), expected, "block {k} size");
        out.extend(block);
        at += size;
    }
    assert_eq!(at, data.len(), "compressed sizes add up");
    out
}

/// The values of a `DataArray` node, ASCII or zlib binary, as f64.
pub fn array_values(node: roxmltree::Node) -> Vec<f64> {
    let text = node.text().unwrap_or("").trim();
    if node.attribute("format") == Some("ascii") {
        return text
            .split_whitespace()
            .map(|v| v.parse::<f64>().expect("number"))
            .collect();
    }
    assert_eq!(node.attribute("format"), Some("binary"));
    let bytes = decode_vtk_zlib(text);
    let kind = node.attribute("type").expect("type");
    let width = match kind {
        "Float64" | "Int64" => 8,
        "Float32" | "Int32" => 4,
        "UInt8" => 1,
        other => panic!("unexpected type {other}"),
    };
    assert_eq!(bytes.len() % width, 0);
    bytes
        .chunks(width)
        .map(|b| match kind {
            "Float64" => f64::from_le_bytes(b.try_into().expect("8")),
            "Int64" => i64::from_le_bytes(b.try_into().expect("8")) as f64,
            "Float32" => f32::from_le_bytes(b.try_into().expect("4")) as f64,
            "Int32" => i32::from_le_bytes(b.try_into().expect("4")) as f64,
            _ => b[0] as f64,
        })
        .collect()
}

/// The numbers of the `DataArray` named `name`.
pub fn data_array(doc: &roxmltree::Document, name: &str) -> Vec<f64> {
    let node = doc
        .descendants()
        .find(|n| n.has_tag_name("DataArray") && n.attribute("Name") == Some(name))
        .unwrap_or_else(|| panic!("no DataArray {name}"));
    array_values(node)
}

pub fn points(doc: &roxmltree::Document) -> Vec<f64> {
    let node = doc
        .descendants()
        .find(|n| n.has_tag_name("Points"))
        .and_then(|p| p.children().find(|c| c.has_tag_name("DataArray")))
        .expect("Points");
    assert_eq!(node.attribute("NumberOfComponents"), Some("3"));
    array_values(node)
}

pub fn piece_counts(doc: &roxmltree::Document) -> (usize, usize) {
    let piece = doc
        .descendants()
        .find(|n| n.has_tag_name("Piece"))
        .expect("Piece");
    let get = |a: &str| {
        piece
            .attribute(a)
            .expect(a)
            .parse::<usize>()
            .expect("count")
    };
    (get("NumberOfPoints"), get("NumberOfCells"))
}

/// Checks connectivity, offsets and types of a triangle grid.
pub fn check_triangle_cells(doc: &roxmltree::Document) -> (usize, usize) {
    let (n_points, n_cells) = piece_counts(doc);
    assert_eq!(points(doc).len(), 3 * n_points);
    let connectivity = data_array(doc, "connectivity");
    assert_eq!(connectivity.len(), 3 * n_cells);
    assert!(connectivity
        .iter()
        .all(|&i| i >= 0.0 && (i as usize) < n_points));
    let offsets = data_array(doc, "offsets");
    assert_eq!(offsets.len(), n_cells);
    for (k, offset) in offsets.iter().enumerate() {
        assert_eq!(*offset as usize, 3 * (k + 1));
    }
    let types = data_array(doc, "types");
    assert_eq!(types.len(), n_cells);
    assert!(types.iter().all(|&t| t == 5.0), "VTK_TRIANGLE is 5");
    (n_points, n_cells)
}
