//! Evenly spaced streamlines of an n-direction field (§5.3), traced polygon by
//! polygon, as Figs. 5 and 12 draw fields.
//!
//! Each polygon gets one n-direction: its vertices' directions, projected to
//! the polygon's plane (the normal of its vector area), averaged as n-th powers
//! so that the n branches θ_f + 2πk/n are well defined. A face whose vertices
//! disagree (the power average is short, as around a singularity) has no
//! direction and stops the lines that reach it. A line crosses a polygon
//! straight, along the branch (or its opposite) closest to the direction it
//! arrived with, leaves through the first edge it meets (which is right for
//! non-convex polygons too), and continues in the polygon across that edge;
//! boundary and non-manifold edges end it.
//!
//! Spacing follows Jobard & Lefer (1997): a line ends where it comes closer than
//! half the spacing to a nearly parallel line (another line, or itself further
//! back), and new lines are seeded one spacing to either side of the accepted
//! lines, then at polygon centroids no line has reached. Lines of different
//! branch families cross (a 4-field draws as hatching). For odd n a line
//! follows a branch up to sign, so a 3-field reads as three line families.

use crate::mesh::PolyMesh;
use crate::{Error, Result};
use nalgebra::{Vector2, Vector3};
use std::collections::{HashMap, VecDeque};
use std::hash::{BuildHasherDefault, Hasher};

/// The largest mesh extent, in spacings, that [`streamlines`] accepts.
pub const MAX_SPACINGS_ACROSS: f64 = 1e9;

/// Options of [`streamlines`].
#[derive(Debug, Clone)]
pub struct StreamlineOptions {
    /// Distance between neighbouring parallel lines, in mesh units.
    pub spacing: f64,
    /// Upper bound on the work: the samples, a quarter spacing apart, taken
    /// along all lines for the spacing test. Tracing stops there, so a spacing
    /// far below the mesh's size returns partial lines instead of running on.
    pub max_samples: usize,
}

impl StreamlineOptions {
    /// Lines `spacing` apart, at most two million samples.
    pub fn with_spacing(spacing: f64) -> Self {
        Self { spacing, max_samples: 2_000_000 }
    }
}

/// Polylines on the surface: line `k` is `points[offsets[k]..offsets[k + 1]]`.
#[derive(Debug, Clone, Default)]
pub struct Streamlines {
    /// Points of all lines, one after the other; each lies on a mesh edge
    /// except a line's first and last point.
    pub points: Vec<Vector3<f64>>,
    /// Start of each line in `points`, plus the total at the end.
    pub offsets: Vec<u32>,
}

impl Streamlines {
    /// Number of lines.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True if there is no line.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points of line `k`.
    pub fn line(&self, k: usize) -> &[Vector3<f64>] {
        &self.points[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }
}

/// Evenly spaced streamlines of the n-direction field given by one
/// representative direction per vertex (`directions`, V; non-finite entries
/// are ignored), `degree` n in 1..=12.
pub fn streamlines(mesh: &PolyMesh, directions: &[Vector3<f64>], degree: u32, options: &StreamlineOptions) -> Result<Streamlines> {
    if !(1..=12).contains(&degree) {
        return Err(Error::InvalidArgument(format!("degree must be between 1 and 12, got {degree}")));
    }
    if directions.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!(
            "expected one direction per vertex ({}), got {}",
            mesh.vertex_count(),
            directions.len()
        )));
    }
    if !(options.spacing.is_finite() && options.spacing > 0.0) {
        return Err(Error::InvalidArgument(format!("the streamline spacing must be positive and finite, got {}", options.spacing)));
    }
    // Grid cells are counted from the bounding box's corner; beyond 1e9
    // spacings across, no drawing is meaningful and cells would not be exact.
    let positions = mesh.positions();
    let origin = positions.iter().fold(Vector3::repeat(f64::INFINITY), |m, p| m.inf(p));
    let extent = positions.iter().map(|p| (p - origin).amax()).fold(0.0, f64::max);
    if extent / options.spacing > MAX_SPACINGS_ACROSS {
        return Err(Error::InvalidArgument(format!(
            "the streamline spacing {} is below 1e-9 of the mesh's extent {extent:e}: ask for at most 1e9 spacings across",
            options.spacing
        )));
    }
    let field = FaceField::new(mesh, directions, degree);
    let mut tracer = Tracer::new(mesh, &field, options, origin);
    tracer.run();
    Ok(tracer.lines)
}

/// A polygon's plane, its corners in that plane and its field direction.
struct FaceFrame {
    center: Vector3<f64>,
    e1: Vector3<f64>,
    e2: Vector3<f64>,
    /// Angle of branch 0 in (e1, e2); None where the field is undefined.
    theta: Option<f64>,
}

/// Per-face frames and directions, and the corners in face coordinates.
struct FaceField {
    frames: Vec<FaceFrame>,
    corners: Vec<Vector2<f64>>,
    /// Angle between the line directions a line may follow: 2π/n for even n,
    /// π/n for odd n (a branch or its opposite).
    step: f64,
}

impl FaceField {
    fn new(mesh: &PolyMesh, directions: &[Vector3<f64>], degree: u32) -> Self {
        let n = degree as f64;
        let positions = mesh.positions();
        let mut corners = Vec::with_capacity(mesh.corner_count());
        let frames = mesh
            .faces()
            .map(|face| {
                let points: Vec<Vector3<f64>> = face.iter().map(|&v| positions[v as usize]).collect();
                let center = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
                // The frame from offsets scaled to unit size, so that no coordinate scale overflows.
                let size = points.iter().map(|p| (p - center).amax()).fold(0.0, f64::max);
                let offsets: Vec<Vector3<f64>> = points.iter().map(|p| (p - center) / size).collect();
                let area: Vector3<f64> = (0..offsets.len()).map(|i| offsets[i].cross(&offsets[(i + 1) % offsets.len()])).sum();
                let normal = area.try_normalize(0.0).filter(|n| n.iter().all(|x| x.is_finite()));
                let Some(normal) = normal else {
                    corners.extend(std::iter::repeat_n(Vector2::zeros(), points.len()));
                    return FaceFrame { center, e1: Vector3::zeros(), e2: Vector3::zeros(), theta: None };
                };
                // e1 along the longest projected corner offset, for a well-conditioned frame.
                let e1 = offsets
                    .iter()
                    .map(|d| d - normal * normal.dot(d))
                    .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
                    .and_then(|d| d.try_normalize(0.0))
                    .unwrap_or_else(|| normal.cross(&Vector3::x()).normalize());
                let e2 = normal.cross(&e1);
                corners.extend(points.iter().map(|p| Vector2::new((p - center).dot(&e1), (p - center).dot(&e2))));
                let (mut sum, mut count) = (Vector2::zeros(), 0.0);
                for &v in face {
                    let d = directions[v as usize];
                    let (x, y) = (d.dot(&e1), d.dot(&e2));
                    if (x * x + y * y) > 0.0 && (x + y).is_finite() {
                        let phi = y.atan2(x) * n;
                        sum += Vector2::new(phi.cos(), phi.sin());
                        count += 1.0;
                    }
                }
                let theta = (count > 0.0 && sum.norm() > 0.1 * count).then(|| sum.y.atan2(sum.x) / n);
                FaceFrame { center, e1, e2, theta }
            })
            .collect();
        let step = if degree % 2 == 0 { 2.0 * std::f64::consts::PI / n } else { std::f64::consts::PI / n };
        Self { frames, corners, step }
    }

    /// The line direction of face `f` closest to `incoming` (3D), in face coordinates.
    fn closest_direction(&self, f: usize, incoming: &Vector3<f64>) -> Option<Vector2<f64>> {
        let frame = &self.frames[f];
        let theta = frame.theta?;
        let along = Vector2::new(incoming.dot(&frame.e1), incoming.dot(&frame.e2));
        let alpha = along.y.atan2(along.x);
        let k = ((alpha - theta) / self.step).round();
        let angle = theta + k * self.step;
        Some(Vector2::new(angle.cos(), angle.sin()))
    }

    fn lift(&self, f: usize, p: &Vector2<f64>) -> Vector3<f64> {
        let frame = &self.frames[f];
        frame.center + frame.e1 * p.x + frame.e2 * p.y
    }

    fn lift_direction(&self, f: usize, u: &Vector2<f64>) -> Vector3<f64> {
        let frame = &self.frames[f];
        frame.e1 * u.x + frame.e2 * u.y
    }
}

/// Where a straight walk inside a polygon leaves it.
struct Exit {
    /// Local index i of the edge (corner i to corner i + 1).
    edge: usize,
    /// Distance walked, in face coordinates.
    tau: f64,
    /// Parameter along the edge, 0 at corner i.
    s: f64,
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Hashes grid cells (three i64) by multiply-and-rotate: the default SipHash
/// costs more than the distance tests it guards.
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }

    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type CellMap = HashMap<[i64; 3], Vec<u32>, BuildHasherDefault<CellHasher>>;

/// A sample of an accepted or growing line, for the spacing test.
struct Sample {
    point: Vector3<f64>,
    tangent: Vector3<f64>,
    line: u32,
    arc: f64,
}

/// A place one spacing beside a line where another line may start.
struct Candidate {
    face: usize,
    point: Vector2<f64>,
    tangent: Vector3<f64>,
}

struct Tracer<'a> {
    mesh: &'a PolyMesh,
    field: &'a FaceField,
    spacing: f64,
    max_samples: usize,
    samples: Vec<Sample>,
    grid: CellMap,
    lines: Streamlines,
    candidates: VecDeque<Candidate>,
    /// |cos| above which two tangents count as the same line family.
    parallel: f64,
    /// The grid's corner (the mesh's bounding-box minimum).
    origin: Vector3<f64>,
}

impl<'a> Tracer<'a> {
    fn new(mesh: &'a PolyMesh, field: &'a FaceField, options: &StreamlineOptions, origin: Vector3<f64>) -> Self {
        Self {
            mesh,
            field,
            spacing: options.spacing,
            max_samples: options.max_samples,
            samples: Vec::new(),
            grid: CellMap::default(),
            lines: Streamlines { points: Vec::new(), offsets: vec![0] },
            candidates: VecDeque::new(),
            parallel: (0.5 * field.step).cos() - 1e-9,
            origin,
        }
    }

    fn run(&mut self) {
        // Centroid seeds in a fixed pseudo-random order, so that coverage does not
        // sweep the mesh in file order; candidates beside accepted lines come first.
        let face_count = self.mesh.face_count();
        let stride = (0..).map(|k| 7919 + k).find(|&s| gcd(s, face_count.max(1)) == 1).unwrap_or(1);
        let families = (std::f64::consts::PI / self.field.step).round().max(1.0) as usize;
        for i in 0..face_count {
            let f = (i * stride) % face_count;
            for family in 0..families {
                let Some(theta) = self.field.frames[f].theta else { break };
                let angle = theta + family as f64 * self.field.step;
                let tangent = self.field.lift_direction(f, &Vector2::new(angle.cos(), angle.sin()));
                self.seed(f, Vector2::zeros(), tangent);
                while let Some(c) = self.candidates.pop_front() {
                    if self.samples.len() >= self.max_samples {
                        return;
                    }
                    self.seed_beside(c);
                }
                if self.samples.len() >= self.max_samples {
                    return;
                }
            }
        }
    }

    /// Starts lines one spacing to either side of a candidate's line.
    fn seed_beside(&mut self, c: Candidate) {
        let frame = &self.field.frames[c.face];
        let normal = frame.e1.cross(&frame.e2);
        for side in [1.0, -1.0] {
            let offset = normal.cross(&c.tangent) * side;
            if let Some((face, point)) = self.walk(c.face, c.point, offset, self.spacing) {
                self.seed(face, point, c.tangent);
            }
        }
    }

    /// Traces a line through (`face`, `point`) along the face's direction
    /// closest to `tangent`, if no parallel line is within 0.9 spacing.
    fn seed(&mut self, face: usize, point: Vector2<f64>, tangent: Vector3<f64>) {
        let Some(u) = self.field.closest_direction(face, &tangent) else { return };
        let start = self.field.lift(face, &point);
        let t3 = self.field.lift_direction(face, &u);
        if self.blocked(&start, &t3, u32::MAX, 0.0, 0.9 * self.spacing) {
            return;
        }
        let line = self.lines.len() as u32;
        let backward = self.half(line, face, point, -u, -1.0);
        let forward = self.half(line, face, point, u, 1.0);
        let mut points: Vec<Vector3<f64>> = backward.into_iter().rev().collect();
        points.push(start);
        points.extend(forward);
        if points.len() >= 2 {
            self.lines.points.extend(points);
            self.lines.offsets.push(self.lines.points.len() as u32);
        }
    }

    /// One half of a line from its seed: the points after the seed, in order.
    fn half(&mut self, line: u32, mut face: usize, mut point: Vector2<f64>, mut u: Vector2<f64>, sign: f64) -> Vec<Vector3<f64>> {
        let mut out = Vec::new();
        let mut entry: Option<usize> = None;
        let mut arc = 0.0;
        let h = 0.25 * self.spacing;
        let mut next_candidate = 0.0;
        let step_limit = 4 * self.mesh.face_count() + 16;
        for _ in 0..step_limit {
            let Some(exit) = self.exit(face, &point, &u, entry) else { break };
            // Samples along the crossing, for the spacing test and new seeds.
            let pieces = (exit.tau / h).ceil().max(1.0) as usize;
            let t3 = self.field.lift_direction(face, &u);
            for k in 1..=pieces {
                let q = point + u * (exit.tau * k as f64 / pieces as f64);
                let at = self.field.lift(face, &q);
                let walked = arc + exit.tau * k as f64 / pieces as f64;
                if self.samples.len() >= self.max_samples || self.blocked(&at, &t3, line, sign * walked, 0.5 * self.spacing) {
                    // End at the last sample that was clear, so that a line turning
                    // parallel next to another one stops short of it.
                    if k > 1 {
                        out.push(self.field.lift(face, &(point + u * (exit.tau * (k - 1) as f64 / pieces as f64))));
                    }
                    return out;
                }
                self.insert(Sample { point: at, tangent: t3, line, arc: sign * walked });
                if walked >= next_candidate {
                    self.candidates.push_back(Candidate { face, point: q, tangent: t3 });
                    next_candidate = walked + self.spacing;
                }
            }
            arc += exit.tau;
            let Some((next, next_entry, s)) = self.across(face, exit.edge, exit.s) else {
                out.push(self.edge_point(face, exit.edge, exit.s));
                break;
            };
            out.push(self.edge_point(face, exit.edge, exit.s));
            let Some(v) = self.field.closest_direction(next, &t3) else { break };
            let (a, b) = self.corner_pair(next, next_entry);
            // The new direction must point into the polygon (left of its edge).
            if cross2(&(b - a), &v) <= 1e-6 * (b - a).norm() {
                break;
            }
            face = next;
            entry = Some(next_entry);
            point = a + (b - a) * s;
            u = v;
        }
        out
    }

    /// A straight walk of `distance` from (`face`, `point`) along `direction`
    /// (3D, carried from face to face by projection); None if it leaves the mesh.
    fn walk(&self, mut face: usize, mut point: Vector2<f64>, direction: Vector3<f64>, distance: f64) -> Option<(usize, Vector2<f64>)> {
        let mut left = distance;
        let mut entry = None;
        for _ in 0..64 {
            let frame = &self.field.frames[face];
            let u = Vector2::new(direction.dot(&frame.e1), direction.dot(&frame.e2)).try_normalize(0.0)?;
            let exit = self.exit(face, &point, &u, entry)?;
            if exit.tau >= left {
                return Some((face, point + u * left));
            }
            left -= exit.tau;
            let (next, next_entry, s) = self.across(face, exit.edge, exit.s)?;
            let (a, b) = self.corner_pair(next, next_entry);
            face = next;
            entry = Some(next_entry);
            point = a + (b - a) * s;
        }
        None
    }

    /// The first edge the ray point + τ u (τ > 0) meets, skipping the edge it entered by.
    fn exit(&self, face: usize, point: &Vector2<f64>, u: &Vector2<f64>, skip: Option<usize>) -> Option<Exit> {
        let offsets = self.mesh.face_offsets();
        let (start, end) = (offsets[face] as usize, offsets[face + 1] as usize);
        let corners = &self.field.corners[start..end];
        let n = corners.len();
        let mut best: Option<Exit> = None;
        for i in (0..n).filter(|&i| Some(i) != skip) {
            let (a, b) = (corners[i], corners[(i + 1) % n]);
            let e = b - a;
            let den = cross2(u, &e);
            if den.abs() <= 1e-14 * e.norm() {
                continue;
            }
            let tau = cross2(&(a - point), &e) / den;
            let s = cross2(&(a - point), u) / den;
            if tau > 1e-12 * e.norm() && (-1e-9..=1.0 + 1e-9).contains(&s) && best.as_ref().is_none_or(|b| tau < b.tau) {
                best = Some(Exit { edge: i, tau, s: s.clamp(0.0, 1.0) });
            }
        }
        best
    }

    /// The polygon across local edge `edge` of `face`: (face, its local edge, parameter there).
    fn across(&self, face: usize, edge: usize, s: f64) -> Option<(usize, usize, f64)> {
        let topology = self.mesh.topology();
        let offsets = self.mesh.face_offsets();
        let corner = offsets[face] as usize + edge;
        let corners = topology.edge_corners(topology.corner_edge(corner));
        if corners.len() != 2 {
            return None;
        }
        let other = corners.iter().map(|&c| c as usize).find(|&c| c != corner)?;
        let next = topology.corner_face(other);
        let local = other - offsets[next] as usize;
        // Same vertex at the edge's start: same parameter; else reversed.
        let fv = self.mesh.face_vertices();
        let same = fv[other] == fv[corner];
        Some((next, local, if same { s } else { 1.0 - s }))
    }

    /// Corners `edge` and `edge + 1` of `face`, in face coordinates.
    fn corner_pair(&self, face: usize, edge: usize) -> (Vector2<f64>, Vector2<f64>) {
        let offsets = self.mesh.face_offsets();
        let (start, n) = (offsets[face] as usize, self.mesh.face_degree(face));
        (self.field.corners[start + edge], self.field.corners[start + (edge + 1) % n])
    }

    /// The point at parameter `s` on local edge `edge` of `face`, on the mesh edge itself.
    fn edge_point(&self, face: usize, edge: usize, s: f64) -> Vector3<f64> {
        let f = self.mesh.face(face);
        let positions = self.mesh.positions();
        let (a, b) = (positions[f[edge] as usize], positions[f[(edge + 1) % f.len()] as usize]);
        a + (b - a) * s
    }

    fn cell(&self, p: &Vector3<f64>) -> [i64; 3] {
        // At most 2e9 cells across (see MAX_SPACINGS_ACROSS); clamped for points a little outside the box.
        [0, 1, 2].map(|i| ((p[i] - self.origin[i]) / (0.5 * self.spacing)).floor().clamp(-4e9, 4e9) as i64)
    }

    fn insert(&mut self, sample: Sample) {
        let cell = self.cell(&sample.point);
        self.grid.entry(cell).or_default().push(self.samples.len() as u32);
        self.samples.push(sample);
    }

    /// True if a parallel sample lies within `radius` of `point`: of another
    /// line, or of `line` itself more than two spacings of arc away. Tangents
    /// are unit vectors (lifted from unit directions in orthonormal frames).
    fn blocked(&self, point: &Vector3<f64>, tangent: &Vector3<f64>, line: u32, arc: f64, radius: f64) -> bool {
        let [x, y, z] = self.cell(point);
        // Cells are half a spacing wide: the radius reaches this many of them.
        let reach = (radius / (0.5 * self.spacing)).ceil() as i64;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for dz in -reach..=reach {
                    let Some(bucket) = self.grid.get(&[x + dx, y + dy, z + dz]) else { continue };
                    for &i in bucket {
                        let s = &self.samples[i as usize];
                        if (s.point - point).norm_squared() >= radius * radius {
                            continue;
                        }
                        if s.line == line && (s.arc - arc).abs() <= 2.0 * self.spacing {
                            continue;
                        }
                        if s.tangent.dot(tangent).abs() >= self.parallel {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
