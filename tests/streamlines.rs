//! Streamlines of n-direction fields: straight and evenly spaced for a constant
//! field, circles for a rotation, hatching for a 4-field, spacing kept on a
//! curved surface, non-convex polygons crossed, bad input refused.

use nalgebra::Vector3;
use polyddg::apps::direction_field::{smoothest_direction_field, DirectionFieldOptions};
use polyddg::apps::streamlines::{streamlines, StreamlineOptions, Streamlines};
use polyddg::generate;
use polyddg::mesh::PolyMesh;

fn constant(mesh: &PolyMesh, d: Vector3<f64>) -> Vec<Vector3<f64>> {
    vec![d; mesh.vertex_count()]
}

fn length(line: &[Vector3<f64>]) -> f64 {
    line.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// Distinct values of `coordinate` over lines that are straight in it, sorted.
fn levels(lines: &Streamlines, coordinate: usize) -> Vec<f64> {
    let mut out: Vec<f64> = (0..lines.len()).map(|k| lines.line(k)[0][coordinate]).collect();
    out.sort_by(f64::total_cmp);
    out
}

#[test]
fn a_constant_field_gives_straight_lines_one_spacing_apart() {
    let mesh = generate::grid_quads(40, 40);
    let spacing = 0.05;
    let lines = streamlines(&mesh, &constant(&mesh, Vector3::x()), 1, &StreamlineOptions::with_spacing(spacing)).unwrap();
    assert!(lines.len() >= 15, "{} lines", lines.len());
    for k in 0..lines.len() {
        let line = lines.line(k);
        let y = line[0].y;
        assert!(line.iter().all(|p| (p.y - y).abs() < 1e-12 && p.z == 0.0), "line {k} is not horizontal");
        // Lines cross the whole square unless they started beside the border.
        assert!(length(line) > 0.999 || lines.len() < 2, "line {k} has length {}", length(line));
    }
    let ys = levels(&lines, 1);
    let gaps: Vec<f64> = ys.windows(2).map(|w| w[1] - w[0]).collect();
    let (lo, hi) = gaps.iter().fold((f64::MAX, 0.0f64), |(lo, hi), &g| (lo.min(g), hi.max(g)));
    println!("{} lines, gaps {lo:.4}..{hi:.4}", lines.len());
    assert!(lo > 0.99 * spacing && hi < 1.01 * spacing, "gaps {lo}..{hi}");
    // The square is covered to within one spacing of each side.
    assert!(ys[0] < spacing && *ys.last().unwrap() > 1.0 - spacing);
}

#[test]
fn a_four_field_is_drawn_as_hatching_in_both_directions() {
    let mesh = generate::grid_quads(30, 30);
    let diagonal = Vector3::new(1.0, 1.0, 0.0).normalize();
    let lines = streamlines(&mesh, &constant(&mesh, diagonal), 4, &StreamlineOptions::with_spacing(0.1)).unwrap();
    let (mut along, mut across) = (0, 0);
    for k in 0..lines.len() {
        let line = lines.line(k);
        let d = (line[line.len() - 1] - line[0]).normalize();
        let c = d.dot(&diagonal).abs();
        if c > 1.0 - 1e-9 {
            along += 1;
        } else if c < 1e-9 {
            across += 1;
        } else {
            panic!("line {k} runs along {d:?}, neither branch of the field");
        }
    }
    println!("{along} lines along, {across} across");
    assert!(along >= 40 && across >= 40, "{along} along, {across} across");
}

#[test]
fn a_three_field_is_drawn_as_three_straight_line_families() {
    // For odd n a line follows a branch up to sign: a constant 3-field's
    // lines run straight along 0°, 60° and 120° (either way along each).
    let mesh = generate::grid_quads(30, 30);
    let lines = streamlines(&mesh, &constant(&mesh, Vector3::x()), 3, &StreamlineOptions::with_spacing(0.1)).unwrap();
    let mut families = [0; 3];
    for k in 0..lines.len() {
        let line = lines.line(k);
        let d = (line[line.len() - 1] - line[0]).normalize();
        let family = (0..3).find(|&j| {
            let a = j as f64 * std::f64::consts::PI / 3.0;
            d.dot(&Vector3::new(a.cos(), a.sin(), 0.0)).abs() > 1.0 - 1e-9
        });
        let family = family.unwrap_or_else(|| panic!("line {k} runs along {d:?}, no branch of the field"));
        assert!(line.windows(2).all(|w| (w[1] - w[0]).normalize().dot(&d) > 1.0 - 1e-9), "line {k} bends");
        families[family] += 1;
    }
    println!("3-field: {families:?} lines along 0°, 60°, 120°");
    assert!(families.iter().all(|&c| c >= 8), "{families:?}");
}

#[test]
fn lines_stop_at_the_face_around_a_singularity() {
    // A source field x − c about a point inside one quad: its corners'
    // directions disagree, so that face has no direction and no line enters it.
    let mesh = generate::grid_quads(21, 21);
    // Near the middle of quad (10, 10): the corners' unit directions sum to
    // 0.14 in length, below the 0.1 · 4 at which a face is given a direction.
    let c = Vector3::new(10.54 / 21.0, 10.47 / 21.0, 0.0);
    let directions: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| p - c).collect();
    let lines = streamlines(&mesh, &directions, 1, &StreamlineOptions::with_spacing(0.04)).unwrap();
    let h = 1.0 / 21.0;
    // Strictly inside the grid cell of c: a line may end on its edges, but
    // no segment (whose midpoint lies in the face it crosses) may cross it.
    let (i, j) = ((c.x / h).floor(), (c.y / h).floor());
    let inside = |p: &Vector3<f64>| p.x > i * h + 1e-9 && p.x < (i + 1.0) * h - 1e-9 && p.y > j * h + 1e-9 && p.y < (j + 1.0) * h - 1e-9;
    let nearest = lines.points.iter().map(|p| (p - c).norm()).fold(f64::MAX, f64::min);
    println!("source field: {} lines, nearest point {:.3} h from the singularity", lines.len(), nearest / h);
    assert!(lines.len() >= 20, "{} lines", lines.len());
    let crossing = (0..lines.len()).any(|k| lines.line(k).windows(2).any(|w| inside(&((w[0] + w[1]) / 2.0))));
    assert!(!crossing && !lines.points.iter().any(inside), "a line enters the singular face");
}

#[test]
fn a_rotation_gives_circles() {
    let mesh = generate::grid_quads(60, 60);
    let center = Vector3::new(0.5, 0.5, 0.0);
    let directions: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| Vector3::new(-(p.y - center.y), p.x - center.x, 0.0)).collect();
    let lines = streamlines(&mesh, &directions, 1, &StreamlineOptions::with_spacing(0.06)).unwrap();
    let mut worst: f64 = 0.0;
    let mut closed = 0;
    for k in 0..lines.len() {
        let line = lines.line(k);
        let radii: Vec<f64> = line.iter().map(|p| (p - center).norm()).collect();
        let r0 = radii[0];
        if !(0.15..=0.45).contains(&r0) {
            continue; // near the centre, or leaving the square
        }
        worst = worst.max(radii.iter().map(|r| (r - r0).abs() / r0).fold(0.0, f64::max));
        closed += (length(line) > 5.0 * r0) as usize;
    }
    println!("worst relative radius drift {worst:.4}, {closed} nearly closed circles");
    assert!(closed >= 4, "{closed} circles");
    assert!(worst < 0.001, "radius drifts by {worst}");
}

/// No two points of different lines with parallel tangents are closer than
/// half a spacing (the Jobard–Lefer stopping rule).
fn check_spacing(lines: &Streamlines, spacing: f64) {
    let mut samples = Vec::new();
    for k in 0..lines.len() {
        let line = lines.line(k);
        for w in line.windows(2) {
            let t = (w[1] - w[0]).normalize();
            for j in 0..4 {
                samples.push((k, w[0] + (w[1] - w[0]) * (j as f64 / 4.0), t));
            }
        }
    }
    let mut closest = f64::MAX;
    for (i, a) in samples.iter().enumerate().step_by(7) {
        for b in &samples[i + 1..] {
            if a.0 != b.0 && a.2.dot(&b.2).abs() > 0.9 {
                closest = closest.min((a.1 - b.1).norm());
            }
        }
    }
    println!("closest parallel points of two lines: {closest:.4} (spacing {spacing})");
    assert!(closest > 0.45 * spacing, "lines come within {closest}");
}

#[test]
fn a_smoothest_cross_field_on_a_sphere_keeps_its_spacing() {
    let mesh = generate::cube_sphere(12);
    let field = smoothest_direction_field(&mesh, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
    let spacing = 0.12;
    let lines = streamlines(&mesh, &field.directions, 4, &StreamlineOptions::with_spacing(spacing)).unwrap();
    let total: f64 = (0..lines.len()).map(|k| length(lines.line(k))).sum();
    // Two families over the sphere's area 4π at this spacing: about 2 · 4π / spacing.
    let expected = 2.0 * 4.0 * std::f64::consts::PI / spacing;
    println!("{} lines, total length {total:.1} (area estimate {expected:.1})", lines.len());
    assert!(total > 0.6 * expected && total < 1.4 * expected, "total length {total}");
    for p in &lines.points {
        assert!((p.norm() - 1.0).abs() < 0.02, "point {p:?} is off the sphere");
    }
    check_spacing(&lines, spacing);
}

#[test]
fn non_convex_polygons_are_crossed_straight() {
    let mesh = generate::grid_zigzag(12, 12, 0.25);
    let lines = streamlines(&mesh, &constant(&mesh, Vector3::y()), 2, &StreamlineOptions::with_spacing(0.05)).unwrap();
    assert!(lines.len() >= 15, "{} lines", lines.len());
    for k in 0..lines.len() {
        let line = lines.line(k);
        let x = line[0].x;
        assert!(line.iter().all(|p| (p.x - x).abs() < 1e-12), "line {k} bends");
    }
    let long = (0..lines.len()).filter(|&k| length(lines.line(k)) > 0.99).count();
    assert!(long * 10 >= lines.len() * 8, "{long} of {} lines cross the square", lines.len());
}

#[test]
fn bad_input_is_refused_by_name() {
    let mesh = generate::grid_quads(3, 3);
    let d = constant(&mesh, Vector3::x());
    let e = streamlines(&mesh, &d[1..], 1, &StreamlineOptions::with_spacing(0.1)).unwrap_err();
    assert!(e.to_string().contains("one direction per vertex"), "{e}");
    let e = streamlines(&mesh, &d, 0, &StreamlineOptions::with_spacing(0.1)).unwrap_err();
    assert!(e.to_string().contains("degree"), "{e}");
    for spacing in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = streamlines(&mesh, &d, 1, &StreamlineOptions::with_spacing(spacing)).unwrap_err();
        assert!(e.to_string().contains("spacing"), "{e}");
    }
    // Undefined directions draw nothing there; a tiny spacing stops at the point budget.
    let lines = streamlines(&mesh, &vec![Vector3::new(f64::NAN, 0.0, 0.0); 16], 1, &StreamlineOptions::with_spacing(0.1)).unwrap();
    assert!(lines.is_empty());
    let lines = streamlines(&mesh, &d, 1, &StreamlineOptions { spacing: 1e-6, max_samples: 5000 }).unwrap();
    assert!(!lines.is_empty() && length(lines.line(0)) < 5001.0 * 0.25e-6, "{} lines", lines.len());
}

#[test]
fn any_scale_of_coordinates_against_the_spacing() {
    // Coordinates of 1e150 draw as at 1; a spacing below 1e-9 of the extent is refused.
    let mut mesh = generate::cube_sphere(3);
    let scaled: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| p * 1e150).collect();
    mesh.set_positions(scaled).unwrap();
    let directions: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| p.cross(&Vector3::z()).normalize()).collect();
    let lines = streamlines(&mesh, &directions, 1, &StreamlineOptions::with_spacing(0.3e150)).unwrap();
    assert!(lines.len() >= 3, "{} lines at a spacing of 0.3 radii", lines.len());
    let e = streamlines(&mesh, &directions, 1, &StreamlineOptions::with_spacing(0.2)).unwrap_err();
    assert!(e.to_string().contains("below 1e-9 of the mesh's extent"), "{e}");
    // Just inside the limit the work stops at the sample budget.
    let lines = streamlines(&mesh, &directions, 1, &StreamlineOptions { spacing: 2.1e141, max_samples: 20_000 }).unwrap();
    assert!(!lines.is_empty());
}
