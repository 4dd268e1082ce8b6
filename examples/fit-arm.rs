//! Fits the arm model's link shapes (`robot::ARM`) to ROS-Industrial's collision meshes of the
//! CRB 15000-5/0.95 and prints them as Rust: per link, 64 vertices of the mesh's convex hull and
//! a rounding that holds every mesh vertex.
//!
//! `cargo run --release --example fit-arm -- ../shared/gofa-crb15000/meshes/collision [count]`
//!
//! The vertices are chosen greedily: the six extreme hull vertices along ±x, ±y, ±z, then, one at
//! a time, the hull vertex farthest outside the hull of those chosen. The rounding is the largest
//! distance of any mesh vertex outside the final hull (after rounding the vertices to 0.1 mm),
//! rounded up to 0.1 mm with at least 0.05 mm to spare.

use parry3d::math::Vector;
use parry3d::query::PointQuery;
use parry3d::shape::ConvexPolyhedron;

const LINKS: [&str; 7] = ["base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"];

/// The vertices of a binary STL, in millimetres (the meshes are in metres).
fn read_stl(path: &std::path::Path) -> Result<Vec<Vector>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let count = bytes
        .get(80..84)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
        .ok_or_else(|| format!("{}: too short for an STL", path.display()))?;
    if bytes.len() != 84 + 50 * count {
        return Err(format!("{}: not a binary STL of {count} triangles", path.display()));
    }
    let value = |at: usize| f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let mut out = Vec::with_capacity(3 * count);
    for t in 0..count {
        for k in 0..3 {
            let at = 84 + 50 * t + 12 + 12 * k;
            out.push(Vector::new(value(at), value(at + 4), value(at + 8)) * 1000.0);
        }
    }
    Ok(out)
}

fn hull(points: &[Vector]) -> Result<ConvexPolyhedron, String> {
    ConvexPolyhedron::from_convex_hull(points).ok_or_else(|| "a degenerate hull".to_owned())
}

fn fit(mesh: &[Vector], count: usize) -> Result<(Vec<Vector>, f64), String> {
    let (vertices, _) = parry3d::transformation::convex_hull(mesh);
    let mut chosen: Vec<Vector> = Vec::new();
    for d in [Vector::X, -Vector::X, Vector::Y, -Vector::Y, Vector::Z, -Vector::Z] {
        let extreme = vertices.iter().copied().max_by(|a, b| a.dot(d).total_cmp(&b.dot(d)));
        if let Some(p) = extreme.filter(|p| !chosen.contains(p)) {
            chosen.push(p);
        }
    }
    while chosen.len() < count.min(vertices.len()) {
        let h = hull(&chosen)?;
        let farthest = vertices
            .iter()
            .map(|p| (*p, h.distance_to_local_point(*p, true)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(p, _)| p)
            .ok_or_else(|| "an empty mesh".to_owned())?;
        chosen.push(farthest);
    }
    let chosen: Vec<Vector> = chosen.iter().map(|p| (*p * 10.0).round() / 10.0).collect();
    let h = hull(&chosen)?;
    let out = mesh.iter().map(|p| f64::from(h.distance_to_local_point(*p, true))).fold(0.0, f64::max);
    Ok((chosen, ((out + 0.05) * 10.0).ceil() / 10.0))
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let dir = args.next().ok_or("usage: fit-arm MESH_DIR [COUNT]")?;
    let count = args.next().map_or(Ok(64), |c| c.parse().map_err(|e| format!("COUNT: {e}")))?;
    for name in LINKS {
        let mesh = read_stl(&std::path::Path::new(&dir).join(format!("{name}.stl")))?;
        let (points, rounding) = fit(&mesh, count)?;
        println!("    Hull {{\n        name: \"{name}\",\n        rounding: {rounding},\n        points: &[");
        for row in points.chunks(4) {
            let cells: Vec<String> = row
                .iter()
                .map(|p| format!("[{:.1}, {:.1}, {:.1}]", p.x, p.y, p.z).replace("-0.0", "0.0"))
                .collect();
            println!("            {},", cells.join(", "));
        }
        println!("        ],\n    }},");
    }
    Ok(())
}
