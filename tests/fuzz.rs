//! A seeded, deterministic fuzz run over every public entry point: OBJ text
//! (random, mutated, deep continuations, huge indices), flat arrays, CSR
//! matrices (offset, unsorted, duplicate, non-symmetric, singular,
//! indefinite, empty rows, NaN), option values, and valid but nasty meshes
//! (slivers, 5,000-gons, non-manifold fans, collapsed faces, flipped faces,
//! several components, extreme scales).
//!
//! Every call must return a value or an error with a message: no panic, no
//! call over [`CALL_LIMIT`], and after each error the next calls (and a
//! control mesh) still work. The same corpus is written to
//! `target/fuzz/corpus.jsonl` for the wasm run in Node (`tests/fuzz/run.mjs`).

mod common;
#[path = "fuzz/corpus.rs"]
mod corpus;
#[path = "fuzz/json.rs"]
mod json;

use corpus::{Case, Input, Op};
use json::Json;
use nalgebra::{Matrix3, Vector3};
use polyddg::apps::direction_field::{smoothest_direction_field, DirectionFieldOptions};
use polyddg::apps::{contours, curvature, editing, geodesic, interpolation, level_set, parameterization, streamlines};
use polyddg::solve::{solve_symmetric, AmgOptions, PcgOptions, PreconditionerKind, PreparedSolver};
use polyddg::sparse::csr_from_raw;
use polyddg::vector::{self, Connection, TangentFrames};
use polyddg::{dec, generate, read_obj, shape, PolyMesh};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// The longest any single call may take (optimized test build).
const CALL_LIMIT: Duration = Duration::from_secs(10);
/// Seed and size of the corpus (the Node run reads the same file).
const SEED: u64 = 2026;
const CASES: usize = 3200;

type Outcome = Result<(), String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Index arrays as the JS layer reads them: integers in 0..2³², else an error.
fn indices(values: &[f64], what: &str) -> Result<Vec<u32>, String> {
    values
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if v.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&v) {
                Ok(v as u32)
            } else {
                Err(format!("{what}[{i}] = {v} is not a valid index"))
            }
        })
        .collect()
}

fn numbers(args: &[Json], k: usize) -> Result<Vec<f64>, String> {
    args.get(k).and_then(Json::as_numbers).ok_or_else(|| format!("argument {k} is not a number array"))
}

fn option(args: &[Json], key: &str) -> Option<f64> {
    args.first().and_then(|o| o.get(key)).and_then(Json::as_f64)
}

fn vectors(values: &[f64], count: usize) -> Result<Vec<Vector3<f64>>, String> {
    if values.len() != 3 * count {
        return Err(format!("expected {} values, got {}", 3 * count, values.len()));
    }
    Ok(values.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])).collect())
}

/// `Ok` after checking a result's length.
fn sized(length: usize, expected: usize) -> Outcome {
    if length == expected {
        Ok(())
    } else {
        Err(format!("a result of length {length}, expected {expected}"))
    }
}

/// The Rust counterpart of one JS mesh method.
fn call(mesh: &PolyMesh, op: &Op) -> Outcome {
    let a = &op.args;
    let nv = mesh.vertex_count();
    match op.method {
        "diagnostics" => {
            let d = mesh.diagnostics();
            assert_eq!(d.vertex_count, nv);
            Ok(())
        }
        "vertexAreas" => sized(dec::vertex_areas(mesh).len(), nv),
        "faceAreas" => sized(dec::face_areas(mesh).len(), mesh.face_count()),
        "vertexNormals" => sized(dec::vertex_normals(mesh).len(), nv),
        "laplacian" => dec::laplacian(mesh, a[0].as_f64().unwrap_or(1.0)).map(|_| ()).map_err(err),
        "gradient" => sized(dec::gradient(mesh).rows(), 3 * mesh.face_count()),
        "meanCurvature" => curvature::mean_curvature(mesh, 1.0).map(|h| assert_eq!(h.len(), nv)).map_err(err),
        "faceCurvatures" => {
            TangentFrames::new(mesh).map(|t| assert_eq!(shape::face_curvatures(mesh, &t).len(), mesh.face_count())).map_err(err)
        }
        "principalCurvatures" => Connection::levi_civita(mesh).and_then(|c| shape::vertex_curvatures(mesh, &c)).map(|_| ()).map_err(err),
        "smoothestDirectionField" => {
            let degree = option(a, "degree").unwrap_or(1.0);
            let mut constraints = Vec::new();
            if let Some(Json::Arr(items)) = a.first().and_then(|o| o.get("constraints")) {
                for item in items {
                    let vertex = indices(&[item.get("vertex").and_then(Json::as_f64).unwrap_or(f64::NAN)], "vertex")?[0] as usize;
                    let d = item.get("direction").and_then(Json::as_numbers).unwrap_or_default();
                    constraints.push((vertex, vectors(&d, 1)?[0]));
                }
            }
            let options =
                DirectionFieldOptions { degree: degree as u32, constraints, tolerance: option(a, "tolerance"), ..Default::default() };
            smoothest_direction_field(mesh, &options).map(|f| assert_eq!(f.directions.len(), nv)).map_err(err)
        }
        "geodesicDistance" => {
            let sources: Vec<usize> = indices(&numbers(a, 0)?, "sources")?.into_iter().map(|s| s as usize).collect();
            geodesic::geodesic_distance(mesh, &sources, &geodesic::GeodesicOptions::default()).map(|d| assert_eq!(d.len(), nv)).map_err(err)
        }
        "interpolateScalars" => {
            let (vertices, values) = (indices(&numbers(a, 0)?, "vertices")?, numbers(a, 1)?);
            if vertices.len() != values.len() {
                return Err("lengths differ".into());
            }
            let given: Vec<(usize, f64)> = vertices.iter().zip(&values).map(|(&v, &x)| (v as usize, x)).collect();
            interpolation::interpolate_scalars(mesh, &given, 1.0).map(|_| ()).map_err(err)
        }
        "covariantDerivative" => {
            let u = vectors(&numbers(a, 0)?, nv)?;
            let c = Connection::levi_civita(mesh).map_err(err)?;
            vector::covariant_derivative(mesh, &c, &c.to_vertex_coordinates(&u)).map(|_| ()).map_err(err)
        }
        "tutteEmbedding" => parameterization::tutte(mesh).map(|_| ()).map_err(err),
        "arapParameterization" => {
            let options = parameterization::ArapOptions {
                max_iterations: option(a, "maxIterations").unwrap_or(200.0) as usize,
                ..Default::default()
            };
            parameterization::arap(mesh, &options).map(|_| ()).map_err(err)
        }
        "spectralConformal" => {
            let options = parameterization::SpectralOptions {
                max_iterations: option(a, "maxIterations").unwrap_or(200.0) as usize,
                ..Default::default()
            };
            parameterization::spectral_conformal(mesh, &options).map(|_| ()).map_err(err)
        }
        "minimizeDistortion" => {
            let options = parameterization::NewtonOptions {
                max_iterations: option(a, "maxIterations").unwrap_or(100.0) as usize,
                ..Default::default()
            };
            parameterization::minimize_distortion(mesh, &options).map(|_| ()).map_err(err)
        }
        "poissonEditing" => {
            let values = numbers(a, 0)?;
            if values.len() != 9 * mesh.face_count() {
                return Err("wrong length".into());
            }
            let targets: Vec<Matrix3<f64>> = values.chunks_exact(9).map(Matrix3::from_row_slice).collect();
            editing::poisson_editing(mesh, &targets, &[], &editing::EditingOptions::default()).map(|_| ()).map_err(err)
        }
        "contours" => {
            let camera = vectors(&numbers(a, 0)?, 1)?[0];
            contours::contours(mesh, &camera, 0.0).map(|_| ()).map_err(err)
        }
        "fieldStreamlines" => {
            let d = vectors(&numbers(a, 0)?, nv)?;
            let degree = a.get(1).and_then(Json::as_f64).unwrap_or(f64::NAN);
            let spacing = a.get(2).and_then(|o| o.get("spacing")).and_then(Json::as_f64).unwrap_or(f64::NAN);
            streamlines::streamlines(mesh, &d, degree as u32, &streamlines::StreamlineOptions::with_spacing(spacing))
                .map(|_| ())
                .map_err(err)
        }
        "isolines" => {
            let spacing = a.get(1).and_then(Json::as_f64).unwrap_or(f64::NAN);
            level_set::level_sets(mesh, &numbers(a, 0)?, spacing, 2_000_000).map(|_| ()).map_err(err)
        }
        "displayTriangles" => {
            sized(polyddg::mesh::display_triangles(mesh).faces.len() * 3, polyddg::mesh::display_triangles(mesh).indices.len())
        }
        "toObj" => sized(read_obj(&polyddg::write_obj(mesh)).map_err(err)?.face_count(), mesh.face_count()),
        other => panic!("the corpus names an unknown method {other}"),
    }
}

fn build_mesh(case: &Case) -> Option<(Result<PolyMesh, String>, &[Op])> {
    match &case.input {
        Input::Obj { text, ops } => Some((read_obj(text).map_err(err), ops)),
        Input::Arrays { positions, sizes, vertices, ops } => {
            let mesh = indices(sizes, "faceSizes")
                .and_then(|s| indices(vertices, "faceVertices").map(|v| (s, v)))
                .and_then(|(s, v)| PolyMesh::from_flat(positions, &s, &v).map_err(err));
            Some((mesh, ops))
        }
        Input::Csr { .. } => None,
    }
}

fn solve_case(matrix: &[(&'static str, Json)], rhs: &[f64], options: &Json) -> Outcome {
    let field = |k: &str| matrix.iter().find(|(key, _)| *key == k).map(|(_, v)| v.clone()).ok_or_else(|| format!("no {k}"));
    let dimension = |k: &str| -> Result<usize, String> {
        let v = field(k)?.as_f64().unwrap_or(f64::NAN);
        if v >= 0.0 && v.fract() == 0.0 {
            Ok(v as usize)
        } else {
            Err(format!("{k} = {v}"))
        }
    };
    let (rows, cols) = (dimension("rows")?, dimension("cols")?);
    let indptr = indices(&field("indptr")?.as_numbers().unwrap_or_default(), "indptr")?;
    let idx = indices(&field("indices")?.as_numbers().unwrap_or_default(), "indices")?;
    let values = field("values")?.as_numbers().unwrap_or_default();
    let a = csr_from_raw((rows, cols), indptr, idx, values)?;
    let kind = match options.get("preconditioner") {
        Some(Json::Str(s)) if s == "jacobi" => PreconditionerKind::Jacobi,
        Some(Json::Str(s)) if s == "ic0" => PreconditionerKind::IncompleteCholesky,
        Some(Json::Str(s)) if s == "none" => PreconditionerKind::None,
        Some(Json::Str(s)) if s != "amg" => return Err(format!("unknown preconditioner {s}")),
        _ => PreconditionerKind::Amg,
    };
    let tolerance = options.get("tolerance").and_then(Json::as_f64).unwrap_or(1e-10);
    let max_iterations = options.get("maxIterations").and_then(Json::as_f64);
    if tolerance.is_nan() || tolerance <= 0.0 || max_iterations.is_some_and(|m| m.fract() != 0.0 || m < 1.0) {
        return Err("invalid option".into());
    }
    let pcg = PcgOptions {
        tolerance,
        max_iterations: max_iterations.map(|m| m as usize),
        constant_nullspace: matches!(options.get("constantNullspace"), Some(Json::Bool(true))),
        ..PcgOptions::default()
    };
    let first = solve_symmetric(&a, rhs, None, kind, &pcg).map(|s| assert_eq!(s.x.len(), a.rows())).map_err(err);
    let prepared =
        PreparedSolver::new(a, kind, &AmgOptions::default()).map_err(err).and_then(|mut p| p.solve(rhs, &pcg).map(|_| ()).map_err(err));
    first.and(prepared)
}

/// Runs `f`, turning a panic into a failure naming the case, and timing it.
fn guarded(label: &str, what: &str, failures: &mut Vec<String>, f: impl FnOnce() -> Outcome) -> Option<Outcome> {
    let start = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(f));
    let elapsed = start.elapsed();
    if elapsed > CALL_LIMIT {
        failures.push(format!("{label}: {what} took {elapsed:?}"));
    }
    match outcome {
        Ok(Err(message)) if message.trim().is_empty() => {
            failures.push(format!("{label}: {what} failed with an empty message"));
            None
        }
        Ok(outcome) => Some(outcome),
        Err(panic) => {
            let message = panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()));
            failures.push(format!("{label}: {what} panicked: {}", message.unwrap_or_default()));
            None
        }
    }
}

#[test]
fn every_entry_point_answers_every_input() {
    let cases = corpus::corpus(SEED, CASES);
    // The corpus for the wasm run in Node.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fuzz");
    std::fs::create_dir_all(&dir).unwrap();
    let mut text = String::new();
    for case in &cases {
        case.to_json().write(&mut text);
        text.push('\n');
    }
    std::fs::write(dir.join("corpus.jsonl"), text).unwrap();

    let control = generate::cube_sphere(4);
    let control_curvature = curvature::mean_curvature(&control, 1.0).unwrap();
    let (mut failures, mut calls, mut errors) = (Vec::new(), 0usize, 0usize);
    let started = Instant::now();
    for (k, case) in cases.iter().enumerate() {
        let label = format!("case {k} ({})", case.label);
        let case_start = Instant::now();
        match (&case.input, build_mesh(case)) {
            (_, Some((built, ops))) => {
                calls += 1;
                let Some(built) = guarded(&label, "building the mesh", &mut failures, || built.map(|_| ())) else { continue };
                if built.is_err() {
                    errors += 1;
                    continue;
                }
                let Some((Ok(mesh), _)) = build_mesh(case) else { continue };
                for op in ops {
                    calls += 1;
                    let op_start = Instant::now();
                    if let Some(Err(message)) = guarded(&label, op.method, &mut failures, || call(&mesh, op)) {
                        if op.must_succeed {
                            failures.push(format!("{label}: {} is defined on every mesh but failed: {message}", op.method));
                        }
                        errors += 1;
                    }
                    if op_start.elapsed() > Duration::from_millis(500) {
                        eprintln!("fuzz: {label}: {} took {:.2} s", op.method, op_start.elapsed().as_secs_f64());
                    }
                }
            }
            (Input::Csr { matrix, rhs, options }, None) => {
                calls += 1;
                if let Some(Err(_)) = guarded(&label, "solveSymmetric / prepareSolver", &mut failures, || solve_case(matrix, rhs, options))
                {
                    errors += 1;
                }
            }
            _ => unreachable!(),
        }
        if case_start.elapsed() > Duration::from_secs(1) {
            eprintln!("fuzz: {label} took {:.1} s", case_start.elapsed().as_secs_f64());
        }
        // After every case the library still works.
        if k % 40 == 0 {
            assert_eq!(curvature::mean_curvature(&control, 1.0).unwrap(), control_curvature, "after {label}");
        }
    }
    eprintln!(
        "fuzz: {} cases, {calls} calls, {errors} clean errors, {} failures, {:.1} s",
        cases.len(),
        failures.len(),
        started.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}
