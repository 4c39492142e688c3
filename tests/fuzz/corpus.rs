//! The fuzz corpus: seeded, deterministic cases in terms of the JavaScript
//! API (a method name and JSON arguments), so that the native run and the
//! wasm run in Node (`tests/fuzz/run.mjs`) drive the same inputs.

use super::json::Json;
use crate::common::Rng;
use polyddg::{generate, write_obj, PolyMesh};

/// One case: how to build the input and what to call on it.
pub struct Case {
    /// A short label for reports.
    pub label: String,
    pub input: Input,
}

pub enum Input {
    /// `Mesh.fromObj(text)`, then `ops` on the mesh.
    Obj { text: String, ops: Vec<Op> },
    /// `Mesh.fromArrays(positions, faceSizes, faceVertices)` (numbers as
    /// given, so invalid indices such as -1 or 1.5 reach the bindings), then `ops`.
    Arrays { positions: Vec<f64>, sizes: Vec<f64>, vertices: Vec<f64>, ops: Vec<Op> },
    /// `solveSymmetric(matrix, rhs, options)` and `prepareSolver(matrix).solve(rhs)`.
    Csr { matrix: Vec<(&'static str, Json)>, rhs: Vec<f64>, options: Json },
}

/// A method call on a mesh: its JS name and arguments.
#[derive(Clone)]
pub struct Op {
    pub method: &'static str,
    pub args: Vec<Json>,
    /// The call must return a value, not an error: set on the valid nasty
    /// meshes for the operations that the messy-mesh policy defines everywhere.
    pub must_succeed: bool,
}

fn op(method: &'static str, args: Vec<Json>) -> Op {
    Op { method, args, must_succeed: false }
}

/// Operations that return values (NaN where undefined) on every mesh that
/// loads, whatever its defects: degenerate, isolated, cancelling, non-manifold
/// or flipped elements and several components.
const DEFINED_ON_EVERY_MESH: &[&str] = &[
    "diagnostics",
    "vertexAreas",
    "faceAreas",
    "vertexNormals",
    "laplacian",
    "gradient",
    "meanCurvature",
    "faceCurvatures",
    "principalCurvatures",
    "covariantDerivative",
    "contours",
    "isolines",
    "displayTriangles",
    "toObj",
];

fn numbers(values: impl IntoIterator<Item = f64>) -> Json {
    Json::Arr(values.into_iter().map(Json::Num).collect())
}

fn object(fields: Vec<(&str, Json)>) -> Json {
    Json::Obj(fields.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
}

/// How many calls at the end of [`battery`] have invalid arguments.
const INVALID_CALLS: usize = 5;

/// Every mesh entry point, with arguments sized for a mesh of `v` vertices and `f` faces.
pub fn battery(v: usize, f: usize, rng: &mut Rng) -> Vec<Op> {
    let vertex = |rng: &mut Rng| rng.index(v.max(1)) as f64;
    let mut ops = vec![
        op("diagnostics", vec![]),
        op("vertexAreas", vec![]),
        op("faceAreas", vec![]),
        op("vertexNormals", vec![]),
        op("laplacian", vec![Json::Num(1.0)]),
        op("gradient", vec![]),
        op("meanCurvature", vec![]),
        op("faceCurvatures", vec![]),
        op("principalCurvatures", vec![]),
        op("smoothestDirectionField", vec![object(vec![("degree", Json::Num(4.0)), ("tolerance", Json::Num(1e-6))])]),
        op(
            "smoothestDirectionField",
            vec![object(vec![
                ("degree", Json::Num(1.0)),
                ("constraints", Json::Arr(vec![object(vec![("vertex", Json::Num(vertex(rng))), ("direction", numbers([1.0, 0.5, 0.2]))])])),
            ])],
        ),
        op("geodesicDistance", vec![numbers([vertex(rng)]), object(vec![])]),
        // Every other vertex: past ten sources the Poisson step refactors L with them held.
        op("geodesicDistance", vec![numbers((0..v).step_by(2).map(|i| i as f64))]),
        op("interpolateScalars", vec![numbers([0.0, vertex(rng)]), numbers([1.0, -1.0])]),
        op("covariantDerivative", vec![numbers((0..3 * v).map(|i| ((i * 7) % 5) as f64 - 2.0))]),
        op("tutteEmbedding", vec![]),
        op("arapParameterization", vec![object(vec![("maxIterations", Json::Num(3.0))])]),
        op("spectralConformal", vec![object(vec![("maxIterations", Json::Num(20.0))])]),
        op("minimizeDistortion", vec![object(vec![("maxIterations", Json::Num(3.0))])]),
        op("poissonEditing", vec![numbers((0..f).flat_map(|_| [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]))]),
        op("contours", vec![numbers([3.0, 2.0, 1.0])]),
        op(
            "fieldStreamlines",
            vec![numbers((0..3 * v).map(|i| ((i * 5) % 7) as f64 - 3.0)), Json::Num(4.0), object(vec![("spacing", Json::Num(0.2))])],
        ),
        op("isolines", vec![numbers((0..v).map(|i| ((i * 3) % 11) as f64 * 0.1)), Json::Num(0.25)]),
        op("displayTriangles", vec![]),
        op("toObj", vec![]),
    ];
    // Invalid arguments of the same calls.
    ops.push(op("geodesicDistance", vec![numbers([v as f64 + 5.0])]));
    ops.push(op("interpolateScalars", vec![numbers([0.0]), numbers([f64::NAN])]));
    ops.push(op("laplacian", vec![Json::Num(-1.0)]));
    ops.push(op("smoothestDirectionField", vec![object(vec![("degree", Json::Num(13.0))])]));
    ops.push(op("isolines", vec![numbers((0..v).map(|_| 1.0)), Json::Num(-1.0)]));
    ops
}

/// A valid OBJ file to mutate.
fn seed_obj(rng: &mut Rng) -> String {
    match rng.index(4) {
        0 => write_obj(&generate::cube_sphere(3)),
        1 => write_obj(&generate::grid_hexagons(3)),
        2 => write_obj(&generate::torus(1.0, 0.4, 6, 4, generate::TorusTiling::Hexagons)),
        _ => std::fs::read_to_string(crate::common::shared_mesh_dir().join("spot_control_mesh.obj")).unwrap(),
    }
}

/// Byte-level and token-level mutations of OBJ text.
fn mutate_obj(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for _ in 0..1 + rng.index(4) {
        if lines.is_empty() {
            break;
        }
        let i = rng.index(lines.len());
        match rng.index(9) {
            0 => lines[i] = format!("f 1 2 {}", [0i64, -1, 4_000_000_000, i64::MAX, -999_999][rng.index(5)]),
            1 => lines[i] = format!("v {} 0 0", ["nan", "inf", "-inf", "1e400", "0x10", ""][rng.index(6)]),
            2 => lines[i].push_str(" \\"),
            3 => {
                lines.remove(i);
            }
            4 => lines.insert(i, lines[i].clone()),
            5 => lines[i] = lines[i].chars().rev().collect(),
            6 => lines[i] = "f 1/2/3/4 2//x 3".into(),
            7 => lines[i] = format!("f {}", (1..=rng.index(6)).map(|k| k.to_string()).collect::<Vec<_>>().join(" ")),
            _ => lines[i] = "vt 0.5 0.5\nvn 0 0 1\ng group\ns off\nusemtl x\no name".into(),
        }
    }
    lines.join(if rng.index(2) == 0 { "\n" } else { "\r\n" })
}

/// Random printable and control characters.
fn random_text(rng: &mut Rng, length: usize) -> String {
    const ALPHABET: &[u8] = b"vf /\\-0123456789.e\n\t#vt vn\r\x0bNaNinf";
    let mut s: String = (0..length).map(|_| ALPHABET[rng.index(ALPHABET.len())] as char).collect();
    if rng.index(3) == 0 {
        s.push('\u{FEFF}');
        s.push('é');
    }
    s
}

/// Valid but nasty meshes: slivers, huge polygons, non-manifold fans,
/// duplicated, isolated and collapsed elements, flipped faces, components.
fn nasty_mesh(rng: &mut Rng) -> (String, PolyMesh) {
    match rng.index(9) {
        0 => {
            // A sliver: one vertex of a triangle pulled onto the opposite edge
            // to area/edge² ≈ 1e-14.
            let mut mesh = generate::grid_triangles(4, 4);
            let mut p = mesh.positions().to_vec();
            let face = mesh.face(5).to_vec();
            let (a, b) = (p[face[1] as usize], p[face[2] as usize]);
            p[face[0] as usize] = (a + b) / 2.0 + (b - a).cross(&nalgebra::Vector3::z()).normalize() * 1e-14 * (b - a).norm();
            mesh.set_positions(p).unwrap();
            ("sliver triangle".into(), mesh)
        }
        1 => {
            let n = [500, 2000, 5000][rng.index(3)];
            let positions = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    let r = if k % 2 == 0 { 1.0 } else { 0.7 };
                    nalgebra::Vector3::new(r * a.cos(), r * a.sin(), 0.1 * (5.0 * a).sin())
                })
                .collect();
            (format!("one {n}-gon"), PolyMesh::new(positions, &[(0..n).collect()]).unwrap())
        }
        2 => {
            // Three quads sharing one edge (a non-manifold fan), plus a fourth.
            let p = [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, -1.0, 0.0],
                [0.0, -1.0, 0.0],
                [1.0, 0.0, 1.0],
                [0.0, 0.0, 1.0],
            ];
            let positions = p.iter().map(|c| nalgebra::Vector3::new(c[0], c[1], c[2])).collect();
            let faces = vec![vec![0, 1, 2, 3], vec![1, 0, 5, 4], vec![0, 1, 6, 7]];
            ("non-manifold fan".into(), PolyMesh::new(positions, &faces).unwrap())
        }
        3 => {
            // Two cubes touching at one vertex (a non-manifold vertex) and an isolated vertex.
            let a = generate::cube_sphere(2);
            let mut positions = a.positions().to_vec();
            let shift = positions[0] * 2.0;
            let offset = positions.len();
            positions.extend(a.positions().iter().map(|p| shift - p));
            positions.push(nalgebra::Vector3::new(9.0, 9.0, 9.0));
            let mut faces: Vec<Vec<usize>> = a.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
            faces.extend(a.faces().map(|f| f.iter().rev().map(|&v| if v == 0 { 0 } else { v as usize + offset }).collect()));
            ("two cubes at a vertex, isolated vertex".into(), PolyMesh::new(positions, &faces).unwrap())
        }
        4 => {
            // A collapsed quad (all four vertices at one point) inside a grid.
            let mut mesh = generate::grid_quads(4, 4);
            let mut p = mesh.positions().to_vec();
            let face = mesh.face(6).to_vec();
            let c = p[face[0] as usize];
            for &v in &face {
                p[v as usize] = c;
            }
            mesh.set_positions(p).unwrap();
            ("collapsed quad".into(), mesh)
        }
        5 => {
            // Half the faces flipped.
            let mesh = generate::cube_sphere(3);
            let faces: Vec<Vec<usize>> = mesh
                .faces()
                .enumerate()
                .map(|(f, face)| {
                    let mut face: Vec<usize> = face.iter().map(|&v| v as usize).collect();
                    if f % 2 == 0 {
                        face.reverse();
                    }
                    face
                })
                .collect();
            ("flipped faces".into(), PolyMesh::new(mesh.positions().to_vec(), &faces).unwrap())
        }
        6 => {
            // Vertices whose face vector areas cancel: a folded strip.
            let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
            let positions = positions.iter().map(|c| nalgebra::Vector3::new(c[0], c[1], c[2])).collect();
            ("cancelling normals".into(), PolyMesh::new(positions, &[vec![0, 1, 2, 3], vec![3, 2, 4, 5]]).unwrap())
        }
        7 => {
            // Two components of different kinds.
            let a = generate::grid_hexagons(2);
            let b = generate::cube_sphere(2);
            let mut positions = a.positions().to_vec();
            let offset = positions.len();
            positions.extend(b.positions().iter().map(|p| p + nalgebra::Vector3::new(5.0, 0.0, 0.0)));
            let mut faces: Vec<Vec<usize>> = a.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
            faces.extend(b.faces().map(|f| f.iter().map(|&v| v as usize + offset).collect()));
            ("two components".into(), PolyMesh::new(positions, &faces).unwrap())
        }
        _ => {
            // Coordinates of extreme magnitude.
            let scale = [1e-150, 1e150, 1e-300][rng.index(3)];
            let mesh = generate::cube_sphere(3);
            let mut scaled = mesh.clone();
            scaled.set_positions(mesh.positions().iter().map(|p| p * scale).collect()).unwrap();
            (format!("cube sphere scaled by {scale:e}"), scaled)
        }
    }
}

fn csr_case(rng: &mut Rng) -> (String, Vec<(&'static str, Json)>, Vec<f64>, Json) {
    // Start from a small valid SPD matrix (a path Laplacian plus identity).
    let n = 3 + rng.index(30);
    let mut indptr = vec![0.0];
    let (mut indices, mut values) = (Vec::new(), Vec::new());
    for i in 0..n {
        for j in i.saturating_sub(1)..(i + 2).min(n) {
            indices.push(j as f64);
            values.push(if i == j { 3.0 } else { -1.0 });
        }
        indptr.push(indices.len() as f64);
    }
    let mut rows = n as f64;
    let mut cols = n as f64;
    let label;
    match rng.index(12) {
        0 => {
            label = "offset indptr";
            indptr.iter_mut().for_each(|p| *p += 4.0);
        }
        1 => {
            label = "unsorted row";
            indices.swap(1, 2);
        }
        2 => {
            label = "duplicate entry";
            indices[2] = indices[1];
        }
        3 => {
            label = "non-symmetric";
            values[1] = -1.5;
        }
        4 => {
            label = "singular";
            // Row and column 0 zeroed: a zero diagonal.
            for (k, v) in values.iter_mut().enumerate() {
                if indices[k] == 0.0 || k < indptr[1] as usize {
                    *v = 0.0;
                }
            }
        }
        5 => {
            label = "indefinite";
            values.iter_mut().step_by(3).for_each(|v| *v = -*v);
        }
        6 => {
            label = "empty row";
            let start = indptr[2] as usize;
            let end = indptr[3] as usize;
            indices.drain(start..end);
            values.drain(start..end);
            let removed = (end - start) as f64;
            indptr.iter_mut().skip(3).for_each(|p| *p -= removed);
        }
        7 => {
            label = "NaN value";
            let k = rng.index(values.len());
            values[k] = f64::NAN;
        }
        8 => {
            label = "index out of range";
            indices[0] = n as f64 + 3.0;
        }
        9 => {
            label = "negative or fractional index";
            indices[0] = [-1.0, 0.5, f64::NAN][rng.index(3)];
        }
        10 => {
            label = "wrong dimensions";
            rows = [-1.0, 1.5, 0.0, n as f64 + 1.0][rng.index(4)];
            cols = n as f64 - 1.0;
        }
        _ => label = "valid",
    }
    let rhs: Vec<f64> = match rng.index(5) {
        0 => vec![0.0; n],
        1 => vec![1.0; n + 1],
        2 => (0..n).map(|i| if i == 0 { f64::INFINITY } else { 1.0 }).collect(),
        _ => (0..n).map(|i| (i % 3) as f64 - 1.0).collect(),
    };
    let options = match rng.index(8) {
        0 => object(vec![("tolerance", Json::Num(-1.0))]),
        1 => object(vec![("maxIterations", Json::Num(1.5))]),
        2 => object(vec![("preconditioner", Json::Str("cholesky".into()))]),
        3 => object(vec![("tolerence", Json::Num(1e-6))]),
        4 => object(vec![("constantNullspace", Json::Bool(true))]),
        5 => object(vec![("maxIterations", Json::Num(1.0)), ("tolerance", Json::Num(1e-300))]),
        6 => object(vec![("preconditioner", Json::Str(["jacobi", "ic0", "none", "amg"][rng.index(4)].into()))]),
        _ => Json::Null,
    };
    let matrix = vec![
        ("rows", Json::Num(rows)),
        ("cols", Json::Num(cols)),
        ("indptr", numbers(indptr)),
        ("indices", numbers(indices)),
        ("values", numbers(values)),
    ];
    (label.to_string(), matrix, rhs, options)
}

/// The corpus of seed `seed`, `count` cases.
pub fn corpus(seed: u64, count: usize) -> Vec<Case> {
    let mut rng = Rng::new(seed);
    let mut cases = Vec::with_capacity(count);
    for k in 0..count {
        let case = match k % 8 {
            0 => {
                let length = [0, 10, 200, 2000][rng.index(4)];
                Case {
                    label: "random text".into(),
                    input: Input::Obj { text: random_text(&mut rng, length), ops: vec![op("diagnostics", vec![])] },
                }
            }
            1 | 2 => {
                let text = mutate_obj(&seed_obj(&mut rng), &mut rng);
                Case {
                    label: "mutated OBJ".into(),
                    input: Input::Obj { text, ops: vec![op("meanCurvature", vec![]), op("geodesicDistance", vec![numbers([0.0])])] },
                }
            }
            3 => {
                // Deep line continuations and huge indices.
                let depth = 1 + rng.index(20_000);
                let text = format!(
                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 \\\n{}2 3\nf 1 2 {}\n",
                    "\\\n".repeat(depth),
                    [3u64, 4, u32::MAX as u64 + 2][rng.index(3)]
                );
                Case {
                    label: format!("{depth} continuations"),
                    input: Input::Obj { text, ops: vec![op("laplacian", vec![Json::Num(1.0)])] },
                }
            }
            4 => {
                let v = 4 + rng.index(6);
                let mut positions: Vec<f64> = (0..3 * v).map(|_| rng.range(-1.0, 1.0)).collect();
                let mut sizes = vec![4.0, 3.0];
                let mut vertices: Vec<f64> = vec![0.0, 1.0, 2.0, 3.0, 0.0, 2.0, (v - 1) as f64];
                match rng.index(8) {
                    0 => vertices[rng.index(7)] = -1.0,
                    1 => vertices[rng.index(7)] = 1.5,
                    2 => vertices[rng.index(7)] = v as f64 + 10.0,
                    3 => sizes[0] = 2.0,
                    4 => sizes.push(3.0),
                    5 => positions[rng.index(3 * v)] = f64::NAN,
                    6 => positions.pop().map_or((), |_| ()),
                    _ => sizes[1] = 1e10,
                }
                let ops = battery(v, 2, &mut rng);
                Case { label: "fromArrays".into(), input: Input::Arrays { positions, sizes, vertices, ops } }
            }
            5 | 6 => {
                let (label, matrix, rhs, options) = csr_case(&mut rng);
                Case { label: format!("CSR: {label}"), input: Input::Csr { matrix, rhs, options } }
            }
            _ => {
                let (label, mesh) = nasty_mesh(&mut rng);
                let mut ops = battery(mesh.vertex_count(), mesh.face_count(), &mut rng);
                // The direction field's solvers take polygons of up to 128 vertices (a documented limit).
                let field_defined = mesh.faces().all(|f| f.len() <= 128);
                let valid = ops.len() - INVALID_CALLS;
                for op in &mut ops[..valid] {
                    op.must_succeed = DEFINED_ON_EVERY_MESH.contains(&op.method)
                        || (field_defined && op.method == "smoothestDirectionField" && op.args[0].get("constraints").is_none());
                }
                Case { label, input: Input::Obj { text: write_obj(&mesh), ops } }
            }
        };
        cases.push(case);
    }
    cases
}

impl Case {
    /// The case as one JSON line for `tests/fuzz/run.mjs`.
    pub fn to_json(&self) -> Json {
        let ops = |ops: &[Op]| {
            Json::Arr(
                ops.iter()
                    .map(|o| {
                        object(vec![
                            ("method", Json::Str(o.method.into())),
                            ("args", Json::Arr(o.args.clone())),
                            ("mustSucceed", Json::Bool(o.must_succeed)),
                        ])
                    })
                    .collect(),
            )
        };
        let body = match &self.input {
            Input::Obj { text, ops: o } => vec![("kind", Json::Str("obj".into())), ("text", Json::Str(text.clone())), ("ops", ops(o))],
            Input::Arrays { positions, sizes, vertices, ops: o } => vec![
                ("kind", Json::Str("arrays".into())),
                ("positions", numbers(positions.iter().copied())),
                ("sizes", numbers(sizes.iter().copied())),
                ("vertices", numbers(vertices.iter().copied())),
                ("ops", ops(o)),
            ],
            Input::Csr { matrix, rhs, options } => vec![
                ("kind", Json::Str("csr".into())),
                ("matrix", Json::Obj(matrix.iter().map(|(k, v)| (k.to_string(), v.clone())).collect())),
                ("rhs", numbers(rhs.iter().copied())),
                ("options", options.clone()),
            ],
        };
        let mut fields = vec![("label", Json::Str(self.label.clone()))];
        fields.extend(body);
        object(fields)
    }
}
