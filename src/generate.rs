//! Procedural meshes used by the paper's experiments (§7.1) and by our tests
//! and benchmarks: planar grids of triangles, quads, hexagons and concave
//! zigzag polygons; spheres of quads and of hexagons/pentagons; tori of
//! triangles, quads, sheared quads and hexagons; barycentric duals and fan
//! triangulations; holes; a scan-like subdivided, noisy mesh.

use crate::mesh::PolyMesh;
use nalgebra::Vector3;
use std::collections::HashMap;
use std::f64::consts::TAU;

fn build(positions: Vec<Vector3<f64>>, faces: &[Vec<usize>]) -> PolyMesh {
    PolyMesh::new(positions, faces).unwrap_or_else(|e| unreachable!("generator produced an invalid mesh: {e}"))
}

/// The unit square \[0,1\]² tiled by nx × ny quads in the plane z = 0.
pub fn grid_quads(nx: usize, ny: usize) -> PolyMesh {
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let positions = (0..=ny).flat_map(|j| (0..=nx).map(move |i| Vector3::new(i as f64 / nx as f64, j as f64 / ny as f64, 0.0))).collect();
    let faces: Vec<Vec<usize>> =
        (0..ny).flat_map(|j| (0..nx).map(move |i| vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])).collect();
    build(positions, &faces)
}

/// The unit square tiled by 2 nx ny triangles (each grid quad split along
/// alternating diagonals).
pub fn grid_triangles(nx: usize, ny: usize) -> PolyMesh {
    let quads = grid_quads(nx, ny);
    let faces: Vec<Vec<usize>> = quads
        .faces()
        .enumerate()
        .flat_map(|(k, q)| {
            let q: Vec<usize> = q.iter().map(|&v| v as usize).collect();
            if (k % nx + k / nx) % 2 == 0 {
                [vec![q[0], q[1], q[2]], vec![q[0], q[2], q[3]]]
            } else {
                [vec![q[0], q[1], q[3]], vec![q[1], q[2], q[3]]]
            }
        })
        .collect();
    build(quads.positions().to_vec(), &faces)
}

/// A triangulated equilateral lattice covering the unit square (n triangle
/// rows), used to build hexagonal meshes as its dual.
pub fn lattice_triangles(n: usize) -> PolyMesh {
    let h = 1.0 / n as f64;
    let rows = ((1.0 / (h * 3f64.sqrt() / 2.0)).ceil() as usize).max(1);
    let cols = n + 1;
    let id = |i: usize, j: usize| j * (cols + 1) + i;
    let mut positions = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            let shift = if j % 2 == 1 { 0.5 * h } else { 0.0 };
            positions.push(Vector3::new(i as f64 * h - shift, j as f64 * h * 3f64.sqrt() / 2.0, 0.0));
        }
    }
    let mut faces = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            if j % 2 == 0 {
                faces.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                faces.push(vec![id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            } else {
                faces.push(vec![id(i, j), id(i + 1, j), id(i, j + 1)]);
                faces.push(vec![id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    build(positions, &faces)
}

/// A planar mesh of hexagons: the barycentric dual of [`lattice_triangles`].
pub fn grid_hexagons(n: usize) -> PolyMesh {
    let tri = lattice_triangles(n);
    let centers = crate::dec::face_centers(&tri);
    dual(&tri, |f| centers[f])
}

/// Concave "zigzag" polygons: every edge of an nx × ny quad grid gets a midpoint
/// pushed sideways by `offset` times the cell size, so each cell becomes an
/// octagon with two reflex corners (the concave meshes of Fig. 3).
pub fn grid_zigzag(nx: usize, ny: usize, offset: f64) -> PolyMesh {
    let quads = grid_quads(nx, ny);
    let (hx, hy) = (1.0 / nx as f64, 1.0 / ny as f64);
    let mut positions = quads.positions().to_vec();
    let mut midpoint: HashMap<(u32, u32), usize> = HashMap::new();
    let mut faces = Vec::new();
    for face in quads.faces() {
        let mut polygon = Vec::with_capacity(8);
        for i in 0..4 {
            let (a, b) = (face[i], face[(i + 1) % 4]);
            polygon.push(a as usize);
            let key = (a.min(b), a.max(b));
            let m = *midpoint.entry(key).or_insert_with(|| {
                let (pa, pb) = (positions[a as usize], positions[b as usize]);
                let mut m = (pa + pb) * 0.5;
                if (pa.y - pb.y).abs() < 1e-12 {
                    m.y += offset * hy; // horizontal edge: push up
                } else {
                    m.x += offset * hx; // vertical edge: push right
                }
                positions.push(m);
                positions.len() - 1
            });
            polygon.push(m);
        }
        faces.push(polygon);
    }
    // Boundary midpoints stay on the square's sides.
    for (&(a, b), &m) in &midpoint {
        let (pa, pb) = (quads.positions()[a as usize], quads.positions()[b as usize]);
        let on_boundary =
            |p: Vector3<f64>, q: Vector3<f64>| (p.y == q.y && (p.y == 0.0 || p.y == 1.0)) || (p.x == q.x && (p.x == 0.0 || p.x == 1.0));
        if on_boundary(pa, pb) {
            positions[m] = (pa + pb) * 0.5;
        }
    }
    build(positions, &faces)
}

/// The barycentric dual of a manifold mesh: one face per interior vertex,
/// through the dual vertices `position(f)` of its incident faces in
/// counter-clockwise order. Boundary vertices get no dual face.
pub fn dual(mesh: &PolyMesh, position: impl Fn(usize) -> Vector3<f64>) -> PolyMesh {
    let topo = mesh.topology();
    let offsets = mesh.face_offsets();
    let boundary = topo.boundary_vertices(mesh.vertex_count());
    let mut used = vec![u32::MAX; mesh.face_count()];
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    for (v, &on_boundary) in boundary.iter().enumerate() {
        let corners = topo.vertex_corners(v);
        if on_boundary || corners.is_empty() {
            continue;
        }
        let mut polygon = Vec::with_capacity(corners.len());
        let mut c = corners[0] as usize;
        for _ in 0..corners.len() {
            let f = topo.corner_face(c);
            if used[f] == u32::MAX {
                used[f] = positions.len() as u32;
                positions.push(position(f));
            }
            polygon.push(used[f] as usize);
            // Next face counter-clockwise: across the edge (v_{i-1}, v).
            let (s, e) = (offsets[f] as usize, offsets[f + 1] as usize);
            let previous = if c == s { e - 1 } else { c - 1 };
            let edge = topo.corner_edge(previous);
            let Some(&other) = topo.edge_corners(edge).iter().find(|&&o| topo.corner_face(o as usize) != f) else { break };
            let g = topo.corner_face(other as usize);
            // The corner of g at v.
            c = (offsets[g] as usize..offsets[g + 1] as usize).find(|&k| mesh.face_vertices()[k] as usize == v).unwrap_or(c);
        }
        faces.push(polygon);
    }
    build(positions, &faces)
}

/// Fan triangulation of every face from its first vertex (same vertices).
pub fn fan_triangulate(mesh: &PolyMesh) -> PolyMesh {
    let faces: Vec<Vec<usize>> =
        mesh.faces().flat_map(|f| (1..f.len() - 1).map(move |i| vec![f[0] as usize, f[i] as usize, f[i + 1] as usize])).collect();
    build(mesh.positions().to_vec(), &faces)
}

/// The unit sphere as a cube of 6 n² quads projected radially ("cube sphere").
pub fn cube_sphere(n: usize) -> PolyMesh {
    let mut ids: HashMap<[i64; 3], usize> = HashMap::new();
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    let m = n as i64;
    // Integer cube [-m, m]³: each side has axis k fixed at ±m and (a, b) spanning
    // the other two axes in steps of 2, so that (ua, ub, axis) is right-handed.
    for axis in 0..3 {
        for sign in [-1i64, 1] {
            let (ua, ub) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut vertex = |a: i64, b: i64| {
                let mut key = [0i64; 3];
                key[axis] = sign * m;
                key[ua] = 2 * a - m;
                key[ub] = 2 * b - m;
                *ids.entry(key).or_insert_with(|| {
                    let p = Vector3::new(key[0] as f64, key[1] as f64, key[2] as f64);
                    positions.push(p.normalize());
                    positions.len() - 1
                })
            };
            for a in 0..m {
                for b in 0..m {
                    let mut quad = vec![vertex(a, b), vertex(a + 1, b), vertex(a + 1, b + 1), vertex(a, b + 1)];
                    if sign < 0 {
                        quad.reverse();
                    }
                    faces.push(quad);
                }
            }
        }
    }
    build(positions, &faces)
}

/// The unit sphere as a subdivided icosahedron (20 · 4^level triangles).
pub fn icosphere(level: usize) -> PolyMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<Vector3<f64>> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vector3::new(p[0], p[1], p[2]).normalize())
    .collect();
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut cache: HashMap<(usize, usize), usize> = HashMap::new();
        let mut mid = |a: usize, b: usize, positions: &mut Vec<Vector3<f64>>| {
            *cache.entry((a.min(b), a.max(b))).or_insert_with(|| {
                positions.push(((positions[a] + positions[b]) * 0.5).normalize());
                positions.len() - 1
            })
        };
        faces = faces
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (mid(a, b, &mut positions), mid(b, c, &mut positions), mid(c, a, &mut positions));
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let faces: Vec<Vec<usize>> = faces.iter().map(|f| f.to_vec()).collect();
    build(positions, &faces)
}

/// The unit sphere as hexagons and 12 pentagons: the dual of [`icosphere`]
/// with dual vertices projected to the sphere (non-planar faces).
pub fn hexagon_sphere(level: usize) -> PolyMesh {
    let ico = icosphere(level);
    let centers = crate::dec::face_centers(&ico);
    dual(&ico, |f| centers[f].normalize())
}

/// Tessellations of the torus of [`torus_point`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TorusTiling {
    /// Each grid quad split into two triangles.
    Triangles,
    /// The parameter grid.
    Quads,
    /// The grid with every ring shifted by half a cell (parallelograms).
    ShearedQuads,
    /// The dual of the triangulated grid (hexagons).
    Hexagons,
}

/// The point of the torus with radii (R, r) at angles (u, v):
/// ((R + r cos v) cos u, (R + r cos v) sin u, r sin v).
pub fn torus_point(major: f64, minor: f64, u: f64, v: f64) -> Vector3<f64> {
    Vector3::new((major + minor * v.cos()) * u.cos(), (major + minor * v.cos()) * u.sin(), minor * v.sin())
}

/// The torus of radii (R, r) with `nu` cells around the axis and `nv` around
/// the tube (even for sheared quads), in the given tiling. Outward normals.
pub fn torus(major: f64, minor: f64, nu: usize, nv: usize, tiling: TorusTiling) -> PolyMesh {
    // Sheared rings shift by half a cell each; after nv rings (nv even) the shift
    // is nv/2 whole cells, so ring nv is ring 0 renumbered by that amount.
    let sheared = tiling == TorusTiling::ShearedQuads;
    let wrap = if sheared { nv / 2 } else { 0 };
    let id = |i: usize, j: usize| if j == nv { (i + wrap) % nu } else { j * nu + (i % nu) };
    let shear = |j: usize| if sheared { 0.5 * j as f64 } else { 0.0 };
    let param = |i: usize, j: usize| ((i as f64 + shear(j)) / nu as f64 * TAU, j as f64 / nv as f64 * TAU);
    let positions: Vec<Vector3<f64>> = (0..nv)
        .flat_map(|j| (0..nu).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (u, v) = param(i, j);
            torus_point(major, minor, u, v)
        })
        .collect();
    let quads: Vec<[usize; 4]> =
        (0..nv).flat_map(|j| (0..nu).map(move |i| [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)])).collect();
    match tiling {
        TorusTiling::Quads | TorusTiling::ShearedQuads => build(positions, &quads.iter().map(|q| q.to_vec()).collect::<Vec<_>>()),
        TorusTiling::Triangles | TorusTiling::Hexagons => {
            let mut faces = Vec::new();
            let mut centers = Vec::new();
            for j in 0..nv {
                for i in 0..nu {
                    let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
                    let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                    for tri in [[0, 1, 2], [0, 2, 3]] {
                        faces.push(tri.iter().map(|&k| q[k]).collect::<Vec<_>>());
                        let (su, sv) = tri.iter().fold((0.0, 0.0), |(a, b), &k| {
                            let (u, v) = param(corners[k].0, corners[k].1);
                            (a + u, b + v)
                        });
                        centers.push(torus_point(major, minor, su / 3.0, sv / 3.0));
                    }
                }
            }
            let tri = build(positions, &faces);
            if tiling == TorusTiling::Triangles {
                tri
            } else {
                dual(&tri, |f| centers[f])
            }
        }
    }
}

/// The mesh with a hole: the `hole_faces` faces nearest to face `seed` in
/// the face-adjacency graph (breadth first) removed and unused vertices
/// dropped; also returns, per new vertex and per new face, its index in
/// `mesh`. Opening a closed genus-0 mesh this way gives a disk for
/// parameterization.
pub fn cut_hole(mesh: &PolyMesh, seed: usize, hole_faces: usize) -> (PolyMesh, Vec<u32>, Vec<u32>) {
    let topo = mesh.topology();
    let offsets = mesh.face_offsets();
    let mut removed = vec![false; mesh.face_count()];
    let mut queue = std::collections::VecDeque::from([seed.min(mesh.face_count().saturating_sub(1))]);
    let mut count = 0;
    while let Some(f) = queue.pop_front() {
        if removed[f] || count >= hole_faces {
            continue;
        }
        removed[f] = true;
        count += 1;
        for c in offsets[f] as usize..offsets[f + 1] as usize {
            for &o in topo.edge_corners(topo.corner_edge(c)) {
                let g = topo.corner_face(o as usize);
                if !removed[g] {
                    queue.push_back(g);
                }
            }
        }
    }
    let keep: Vec<bool> = removed.iter().map(|r| !r).collect();
    keep_faces(mesh, &keep)
}

/// The faces with `keep[f]` true, unused vertices dropped; also returns, per
/// new vertex and per new face, its index in `mesh`.
pub fn keep_faces(mesh: &PolyMesh, keep: &[bool]) -> (PolyMesh, Vec<u32>, Vec<u32>) {
    let mut id = vec![u32::MAX; mesh.vertex_count()];
    let mut original = Vec::new();
    let faces: Vec<Vec<usize>> = mesh
        .faces()
        .zip(keep)
        .filter(|(_, &k)| k)
        .map(|(face, _)| {
            face.iter()
                .map(|&v| {
                    if id[v as usize] == u32::MAX {
                        id[v as usize] = original.len() as u32;
                        original.push(v);
                    }
                    id[v as usize] as usize
                })
                .collect()
        })
        .collect();
    let positions = original.iter().map(|&v| mesh.positions()[v as usize]).collect();
    let kept_faces = (0..mesh.face_count() as u32).filter(|&f| keep[f as usize]).collect();
    (build(positions, &faces), original, kept_faces)
}

/// A scan-like quad mesh, as `scanLike` in tests/support/generated.mjs: two
/// rounds of subdivision without smoothing (an n-gon becomes n quads at its
/// centroid and edge midpoints), pseudo-random noise of up to 0.15 mean edges
/// on every coordinate, and three holes (of 400, 900 and 250 faces, grown
/// from faces 0, 50,000 and 90,000 where the mesh has them). The benchmarks'
/// large real-world stand-in: from Blub, 112k vertices.
pub fn scan_like(base: &PolyMesh) -> PolyMesh {
    let mut positions = base.positions().to_vec();
    let mut faces: Vec<Vec<u32>> = base.faces().map(<[u32]>::to_vec).collect();
    for _ in 0..2 {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(4 * faces.len());
        for face in &faces {
            let n = face.len();
            let centroid = face.iter().map(|&v| positions[v as usize]).sum::<Vector3<f64>>() / n as f64;
            positions.push(centroid);
            let c = (positions.len() - 1) as u32;
            let mut mid = |a: u32, b: u32| {
                *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    positions.push((positions[a as usize] + positions[b as usize]) / 2.0);
                    (positions.len() - 1) as u32
                })
            };
            for k in 0..n {
                let (prev, v, after) = (face[(k + n - 1) % n], face[k], face[(k + 1) % n]);
                next.push(vec![v, mid(v, after), c, mid(prev, v)]);
            }
        }
        faces = next;
    }
    let (mut total, mut count) = (0.0, 0);
    for face in &faces {
        for k in 0..face.len() {
            total += (positions[face[k] as usize] - positions[face[(k + 1) % face.len()] as usize]).norm();
            count += 1;
        }
    }
    let amplitude = 0.15 * total / count as f64;
    let mut state = 1u32;
    let mut random = || {
        state = state.wrapping_mul(1664525).wrapping_add(1013904223);
        state as f64 / 2f64.powi(32) * 2.0 - 1.0
    };
    for p in &mut positions {
        for k in 0..3 {
            p[k] += amplitude * random();
        }
    }
    let faces: Vec<Vec<usize>> = faces.iter().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
    let mut mesh = build(positions, &faces);
    for (seed, hole) in [(0, 400), (50_000, 900), (90_000, 250)] {
        mesh = cut_hole(&mesh, seed, hole).0;
    }
    mesh
}
