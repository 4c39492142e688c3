//! Native benchmarks: OBJ loading, Laplacian assembly, SpMV against the memory
//! bandwidth bound, and PCG Poisson solves on quad and hexagon meshes of 10k,
//! 100k and 1M faces. Run with `cargo bench`; prints a Markdown table of
//! medians. `POLYDDG_BENCH_SIZES=10k,100k` restricts the sizes;
//! `POLYDDG_BENCH_ONLY=directional` runs only the §5–§7 table (`solvers`,
//! `applications`, `polygons`, `real`: the others; `real` is the shared
//! real meshes and a generated scan-like one).

use polyddg::solve::{solve_symmetric, PcgOptions, PreconditionerKind};
use polyddg::{dec, generate, read_obj, sparse, write_obj, PolyMesh};
use std::hint::black_box;
use std::time::Instant;

/// Median wall time in seconds of `runs` calls.
fn median(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    times[times.len() / 2]
}

/// STREAM-style triad a = b + s c; returns GB/s counting 24 bytes per element.
fn triad_bandwidth() -> f64 {
    let n = 1 << 24;
    let (b, c) = (vec![1.0f64; n], vec![2.0f64; n]);
    let mut a = vec![0.0f64; n];
    let t = median(7, || {
        for i in 0..n {
            a[i] = b[i] + 3.0 * c[i];
        }
        black_box(&mut a);
    });
    24.0 * n as f64 / t / 1e9
}

fn ms(seconds: f64) -> String {
    if seconds < 1.0 {
        format!("{:.1} ms", seconds * 1e3)
    } else {
        format!("{seconds:.2} s")
    }
}

fn main() {
    let sizes: Vec<(&str, usize)> = vec![("10k", 10_000), ("100k", 100_000), ("1M", 1_000_000)];
    let wanted = std::env::var("POLYDDG_BENCH_SIZES").unwrap_or_else(|_| "10k,100k,1M".into());
    let bandwidth = triad_bandwidth();
    println!("triad bandwidth: {bandwidth:.2} GB/s");
    let only = std::env::var("POLYDDG_BENCH_ONLY").unwrap_or_default();
    if only.is_empty() || only == "solvers" {
        solver_benchmarks(&wanted);
    }
    if only.is_empty() || only == "directional" {
        directional_benchmarks(&wanted);
    }
    if only.is_empty() || only == "applications" {
        application_benchmarks();
    }
    if only.is_empty() || only == "polygons" {
        large_polygon_benchmarks();
    }
    if only.is_empty() || only == "real" {
        real_mesh_benchmarks();
    }
    if !only.is_empty() {
        return;
    }
    println!("\n| mesh | V | F | OBJ load | Laplacian (first, with pattern) | Laplacian (again) | SpMV | SpMV vs bandwidth bound | PCG IC(0) Poisson 1e-8 (setup + solve) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (label, faces) in sizes.into_iter().filter(|(l, _)| wanted.split(',').any(|w| w == *l)) {
        let side = (faces as f64).sqrt().round() as usize;
        let hex_n = ((faces as f64) / 1.155).sqrt().round() as usize;
        for (kind, mesh) in [("quads", generate::grid_quads(side, side)), ("hexagons", generate::grid_hexagons(hex_n))] {
            let runs = if faces >= 1_000_000 { 3 } else { 7 };
            let text = write_obj(&mesh);
            let load = median(runs, || {
                black_box(read_obj(&text).unwrap());
            });
            let first = median(runs, || {
                let fresh =
                    PolyMesh::from_flat_vectors(mesh.positions().to_vec(), &sizes_of(&mesh), mesh.face_vertices().to_vec()).unwrap();
                black_box(dec::laplacian(&fresh, 1.0).unwrap());
            }) - median(runs, || {
                black_box(PolyMesh::from_flat_vectors(mesh.positions().to_vec(), &sizes_of(&mesh), mesh.face_vertices().to_vec()).unwrap());
            });
            let l = dec::laplacian(&mesh, 1.0).unwrap();
            let again = median(runs, || {
                black_box(dec::laplacian(&mesh, 1.0).unwrap());
            });
            let x = vec![1.0; mesh.vertex_count()];
            let mut y = vec![0.0; mesh.vertex_count()];
            let spmv = median(runs * 3, || {
                sparse::spmv(&l, &x, &mut y);
                black_box(&mut y);
            });
            // Bytes that must stream: values + column indices + row pointers + x + y.
            let bytes = (l.nnz() * 12 + l.rows() * 4 + 2 * 8 * l.rows()) as f64;
            let bound = bytes / (bandwidth * 1e9);
            // Neumann Poisson L u = a_v (x − ½): constant kernel, as in benches/wasm.mjs.
            let rhs: Vec<f64> = dec::vertex_areas(&mesh).iter().zip(mesh.positions()).map(|(a, p)| a * (p.x - 0.5)).collect();
            let mut iterations = 0;
            let options = PcgOptions { tolerance: 1e-8, constant_nullspace: true, ..PcgOptions::default() };
            let solve = median(if faces >= 1_000_000 { 1 } else { 3 }, || {
                iterations = solve_symmetric(&l, &rhs, None, PreconditionerKind::IncompleteCholesky, &options).unwrap().iterations;
            });
            println!(
                "| {label} {kind} | {} | {} | {} | {} | {} | {} | {:.2}× | {} ({iterations} it.) |",
                mesh.vertex_count(),
                mesh.face_count(),
                ms(load),
                ms(first.max(again)),
                ms(again),
                ms(spmv),
                spmv / bound,
                ms(solve)
            );
        }
    }
}

/// §5–§7 benchmarks on cube spheres: shape operator and curvatures, a
/// smoothest 4-direction field with three constraints, heat geodesics.
/// A disk-like quad mesh: a cube sphere without its top cap (z > 0.6).
fn cut_cube_sphere(n: usize) -> PolyMesh {
    let sphere = generate::cube_sphere(n);
    let keep: Vec<bool> =
        sphere.faces().map(|f| f.iter().map(|&v| sphere.positions()[v as usize].z).sum::<f64>() / (f.len() as f64) < 0.6).collect();
    generate::keep_faces(&sphere, &keep).0
}

/// Applications: Poisson editing, ARAP, spectral conformal, symmetric Dirichlet, contours.
fn application_benchmarks() {
    use polyddg::apps::contours::ContourExtractor;
    use polyddg::apps::editing::{full_jacobians, poisson_editing, EditingOptions};
    use polyddg::apps::parameterization::{
        arap, mean_conformal_distortion, minimize_distortion, spectral_conformal, ArapOptions, NewtonOptions, SpectralOptions,
    };
    use polyddg::solve::LinearSolver;
    println!("\n| application (native) | V | time | detail |");
    println!("|---|---|---|---|");
    for (n, solver) in [(29, LinearSolver::Auto), (29, LinearSolver::Multigrid), (129, LinearSolver::Auto), (129, LinearSolver::Multigrid)]
    {
        let face = generate::cube_sphere(n);
        let pose: Vec<nalgebra::Vector3<f64>> =
            face.positions().iter().map(|p| nalgebra::Vector3::new(p.x * 1.2, p.y, p.z * 0.9)).collect();
        let targets = full_jacobians(&face, &pose).unwrap();
        let options = EditingOptions { solver, ..EditingOptions::default() };
        let t = median(3, || {
            black_box(poisson_editing(&face, &targets, &[(0, pose[0])], &options).unwrap());
        });
        let (how, solves) = match solver {
            LinearSolver::Multigrid => ("multigrid setup + 3 CG solves to 1e-10", "3 warm-started CG solves"),
            _ => ("factor of L + 3 solves", "3 pairs of triangular solves"),
        };
        println!("| Poisson editing (Eq. 21), cube sphere, {solver:?} | {} | {} | Laplacian + {how} |", face.vertex_count(), ms(t));
        let mut editor = polyddg::apps::editing::PoissonEditor::new(&face, &options).unwrap();
        editor.solve(&face, &targets, &[(0, pose[0])]).unwrap();
        let mut step = 0.0;
        let t = median(9, || {
            // The next frame of a drag: a slightly different stretch.
            step += 0.01;
            let next: Vec<nalgebra::Vector3<f64>> =
                face.positions().iter().map(|p| nalgebra::Vector3::new(p.x * (1.2 + step), p.y, p.z * 0.9)).collect();
            let targets = full_jacobians(&face, &next).unwrap();
            black_box(editor.solve(&face, &targets, &[(0, next[0])]).unwrap());
        });
        println!(
            "| Poisson editing re-solve (prepared), cube sphere, {solver:?} | {} | {} | targets of the next drag frame (incl. their deformation gradients) + {solves} |",
            face.vertex_count(),
            ms(t)
        );
    }
    for n in [36, 110] {
        let disk = cut_cube_sphere(n);
        let mut result = None;
        let t = median(1, || result = Some(arap(&disk, &ArapOptions::default()).unwrap()));
        let r = result.unwrap();
        println!(
            "| ARAP parameterization, cut cube sphere (quads) | {} | {} | {} iterations to ‖∇E‖∞ < 1e-4, {} per iteration |",
            disk.vertex_count(),
            ms(t),
            r.iterations,
            ms(t / r.iterations.max(1) as f64)
        );
        let mut result = None;
        let t = median(1, || result = Some(spectral_conformal(&disk, &SpectralOptions::default()).unwrap()));
        let r = result.unwrap();
        println!(
            "| spectral conformal, cut cube sphere (quads) | {} | {} | {} block iterations, {} CG iterations, mean σ₁/σ₂ {:.5} |",
            disk.vertex_count(),
            ms(t),
            r.iterations,
            r.linear_iterations,
            mean_conformal_distortion(&disk, &r.uv).unwrap()
        );
    }
    let spot = polyddg::read_obj(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/spot_quadrangulated.obj")).unwrap())
        .unwrap();
    let (spot, _, _) = generate::cut_hole(&spot, 0, spot.face_count() / 20);
    let mut result = None;
    let t = median(1, || result = Some(minimize_distortion(&spot, &NewtonOptions::default()).unwrap()));
    let r = result.unwrap();
    println!(
        "| symmetric Dirichlet (projected Newton), Spot with a hole (quads) | {} | {} | {} Newton iterations ({} CG) to ‖∇E‖∞ < 1e-4 from Tutte |",
        spot.vertex_count(),
        ms(t),
        r.iterations,
        r.linear_iterations
    );
    let sphere = generate::cube_sphere(73);
    let extractor = ContourExtractor::new(&sphere).unwrap();
    let mut k = 0.0;
    let t = median(9, || {
        k += 0.3;
        let camera = nalgebra::Vector3::new(3.0 * f64::cos(k), 1.0, 3.0 * f64::sin(k));
        black_box(extractor.extract(&sphere, &camera, 0.0).unwrap());
    });
    println!(
        "| suggestive contours + silhouettes, one camera, cube sphere | {} | {} | extractor built once |",
        sphere.vertex_count(),
        ms(t)
    );
}

/// Multigrid setup and solve against IC(0), and direction-field re-solves.
fn solver_benchmarks(wanted: &str) {
    use polyddg::apps::direction_field::{DirectionFieldOptions, DirectionFieldSolver};
    use polyddg::solve::{pcg, Amg, AmgOptions, IncompleteCholesky, LinearSolver};
    use polyddg::vector::{vector_laplacian, Connection};
    let chosen = |label: &str| wanted.split(',').any(|w| w == label);
    println!("\n| system (native) | unknowns | AMG setup | AMG solve | AMG iterations | IC(0) setup + solve | IC(0) iterations |");
    println!("|---|---|---|---|---|---|---|");
    let tolerance = PcgOptions { tolerance: 1e-8, ..PcgOptions::default() };
    for (label, side, sphere) in [("10k", 100, 41), ("100k", 316, 129), ("1M", 1000, 408)] {
        if !chosen(label) {
            continue;
        }
        let runs = if side >= 1000 { 1 } else { 3 };
        let grid = generate::grid_quads(side, side);
        let l = dec::laplacian(&grid, 1.0).unwrap();
        let rhs: Vec<f64> = dec::vertex_areas(&grid).iter().zip(grid.positions()).map(|(a, p)| a * (p.x - 0.5)).collect();
        let neumann = PcgOptions { constant_nullspace: true, ..tolerance.clone() };
        let sphere_mesh = generate::cube_sphere(sphere);
        let connection = Connection::levi_civita(&sphere_mesh).unwrap();
        let mass: Vec<f64> = dec::vertex_areas(&sphere_mesh).iter().flat_map(|&a| [a, a]).collect();
        let vl = &vector_laplacian(&sphere_mesh, &connection, 1.0, 4).unwrap()
            + &sparse::diagonal(&mass.iter().map(|m| 1e-3 * m).collect::<Vec<_>>());
        let vrhs: Vec<f64> = mass.iter().enumerate().map(|(i, m)| m * ((i % 7) as f64 - 3.0)).collect();
        let cases = [
            ("Neumann Poisson, quad grid", &l, &rhs, &neumann, AmgOptions::default()),
            ("4-direction vector Laplacian + 10⁻³M, cube sphere", &vl, &vrhs, &tolerance, AmgOptions::vector()),
        ];
        for (name, a, b, options, amg_options) in cases {
            let setup = median(runs, || {
                black_box(Amg::new(a, &amg_options).unwrap());
            });
            let amg = Amg::new(a, &amg_options).unwrap();
            let mut iterations = 0;
            let solve = median(runs, || iterations = pcg(a, b, None, &amg, options).unwrap().iterations);
            let (ic0, ic0_iterations) = if a.rows() > 1_500_000 {
                ("—".to_string(), "—".to_string())
            } else {
                let mut it = 0;
                let t = median(1, || it = pcg(a, b, None, &IncompleteCholesky::new(a).unwrap(), options).unwrap().iterations);
                (ms(t), it.to_string())
            };
            println!("| {name} | {} | {} | {} | {iterations} | {ic0} | {ic0_iterations} |", a.rows(), ms(setup), ms(solve));
        }
    }
    // Auto (tol 1e-6 where it runs CG) factors L^∇ of 20k vertices or more at
    // a solver's second constrained solve (the first re-solve, one of the
    // median's five) and solves later ones with a border; the 10k sphere stays with CG.
    println!(
        "\n| 4-direction field (native), cube sphere | V | first solve (setup + solve) | re-solve after one more constraint (Auto) | Multigrid, tol 1e-6 | Multigrid, tol 1e-9 |"
    );
    println!("|---|---|---|---|---|---|");
    for (label, n) in [("10k", 41), ("100k", 129)] {
        if !chosen(label) {
            continue;
        }
        let mesh = generate::cube_sphere(n);
        let nv = mesh.vertex_count();
        let base = vec![(0, nalgebra::Vector3::x()), (nv / 3, nalgebra::Vector3::y()), (nv / 2, nalgebra::Vector3::z())];
        let options = |constraints: &[(usize, nalgebra::Vector3<f64>)], tolerance: f64, solver: LinearSolver| DirectionFieldOptions {
            degree: 4,
            constraints: constraints.to_vec(),
            tolerance: Some(tolerance),
            solver,
            ..Default::default()
        };
        let first = median(3, || {
            let mut solver = DirectionFieldSolver::new(&mesh, 4, 1.0).unwrap();
            black_box(solver.solve(&mesh, &options(&base, 1e-9, LinearSolver::Auto)).unwrap());
        });
        // Median of five: reset to the base constraints, then time the re-solve with one more.
        let resolve = |solver: &mut DirectionFieldSolver, tolerance: f64, kind: LinearSolver| {
            let mut times: Vec<f64> = (0..5)
                .map(|j| {
                    solver.solve(&mesh, &options(&base, tolerance, kind)).unwrap();
                    let mut more = base.clone();
                    more.push(((nv / 7 + 131 * j) % nv, nalgebra::Vector3::new(0.0, 1.0, 1.0)));
                    let t = Instant::now();
                    black_box(solver.solve(&mesh, &options(&more, tolerance, kind)).unwrap());
                    t.elapsed().as_secs_f64()
                })
                .collect();
            times.sort_by(f64::total_cmp);
            times[2]
        };
        let mut factored = DirectionFieldSolver::new(&mesh, 4, 1.0).unwrap();
        let auto = resolve(&mut factored, 1e-6, LinearSolver::Auto);
        let mut multigrid = DirectionFieldSolver::new(&mesh, 4, 1.0).unwrap();
        let (loose, tight) =
            (resolve(&mut multigrid, 1e-6, LinearSolver::Multigrid), resolve(&mut multigrid, 1e-9, LinearSolver::Multigrid));
        println!("| {label} | {nv} | {} | {} | {} | {} |", ms(first), ms(auto), ms(loose), ms(tight));
    }
}

fn directional_benchmarks(wanted: &str) {
    use polyddg::apps::direction_field::{smoothest_direction_field, DirectionFieldOptions};
    use polyddg::apps::geodesic::{geodesic_distance, GeodesicOptions};
    use polyddg::shape::{face_curvatures, vertex_curvatures};
    use polyddg::vector::{Connection, TangentFrames};
    println!("\n| cube sphere | V | F | frames + face curvatures (Eq. 23) | connection + vertex curvatures (Eq. 26) | 4-direction field, 3 constraints | geodesic distance, 1 source |");
    println!("|---|---|---|---|---|---|---|");
    for (label, n) in [("10k", 41), ("100k", 129), ("1M", 408)] {
        if !wanted.split(',').any(|w| w == label) {
            continue;
        }
        let mesh = generate::cube_sphere(n);
        let runs = if n > 200 { 1 } else { 3 };
        let face = median(runs, || {
            let frames = TangentFrames::new(&mesh).unwrap();
            black_box(face_curvatures(&mesh, &frames));
        });
        let vertex = median(runs, || {
            let c = Connection::levi_civita(&mesh).unwrap();
            black_box(vertex_curvatures(&mesh, &c).unwrap());
        });
        let (field, geodesic) = if n > 200 {
            (f64::NAN, f64::NAN)
        } else {
            let constraints = vec![
                (0, nalgebra::Vector3::x()),
                (mesh.vertex_count() / 3, nalgebra::Vector3::y()),
                (mesh.vertex_count() / 2, nalgebra::Vector3::z()),
            ];
            let field = median(runs, || {
                black_box(
                    smoothest_direction_field(
                        &mesh,
                        &DirectionFieldOptions { degree: 4, constraints: constraints.clone(), ..Default::default() },
                    )
                    .unwrap(),
                );
            });
            let geodesic = median(runs, || {
                black_box(geodesic_distance(&mesh, &[0], &GeodesicOptions::default()).unwrap());
            });
            (field, geodesic)
        };
        let show = |t: f64| if t.is_nan() { "—".to_string() } else { ms(t) };
        println!(
            "| {label} | {} | {} | {} | {} | {} | {} |",
            mesh.vertex_count(),
            mesh.face_count(),
            ms(face),
            ms(vertex),
            show(field),
            show(geodesic)
        );
    }
}

/// One large non-planar star polygon: Laplacian assembly (O(n²) per face),
/// pattern included.
fn large_polygon_benchmarks() {
    println!("\n| one n-gon (native) | Laplacian (first, with pattern) | entries |");
    println!("|---|---|---|");
    for n in [1_000, 2_000, 5_000, 10_000] {
        let positions: Vec<nalgebra::Vector3<f64>> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let r = if k % 2 == 0 { 1.0 } else { 0.6 };
                nalgebra::Vector3::new(r * a.cos(), r * a.sin(), 0.2 * (3.0 * a).sin())
            })
            .collect();
        let faces = [(0..n).collect::<Vec<usize>>()];
        let mut entries = 0;
        let time = median(3, || {
            let mesh = PolyMesh::new(positions.clone(), &faces).unwrap();
            entries = black_box(dec::laplacian(&mesh, 1.0).unwrap()).nnz();
        });
        println!("| {n} | {} | {entries} |", ms(time));
    }
}

fn sizes_of(mesh: &PolyMesh) -> Vec<u32> {
    mesh.face_offsets().windows(2).map(|w| w[1] - w[0]).collect()
}

/// The shared real meshes and the scan-like one: curvatures, the
/// unconstrained smoothest 4-field, first and later geodesic queries, and the
/// sparse Cholesky factorization of the heat operator M + t L.
fn real_mesh_benchmarks() {
    use polyddg::apps::direction_field::{smoothest_direction_field, DirectionFieldOptions};
    use polyddg::apps::geodesic::{GeodesicOptions, GeodesicSolver};
    use polyddg::shape::face_curvatures;
    use polyddg::solve::SparseCholesky;
    let read = |file: &str| read_obj(&std::fs::read_to_string(format!("{}/meshes/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap()).unwrap();
    let mut meshes: Vec<(String, PolyMesh)> =
        ["spot_quadrangulated.obj", "blub_quadrangulated.obj", "quadknot.obj", "wingnut.obj", "mountain.obj"]
            .iter()
            .map(|f| (f.to_string(), read(f)))
            .collect();
    meshes.push(("scan-like (generated)".into(), generate::scan_like(&read("blub_quadrangulated.obj"))));
    println!("\n| real mesh (native) | V | F | frames + face curvatures | smoothest 4-field (unconstrained) | geodesic, first query | geodesic, later query | later query, 64 sources | Cholesky of M + t L: analyse + factor | refactor | solve | nnz(L) per row |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, mesh) in &meshes {
        let runs = if mesh.vertex_count() > 50_000 { 3 } else { 5 };
        let curvatures = median(runs, || {
            let frames = polyddg::vector::TangentFrames::new(mesh).unwrap();
            black_box(face_curvatures(mesh, &frames));
        });
        let field = median(runs, || {
            black_box(smoothest_direction_field(mesh, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap());
        });
        let options = GeodesicOptions::default();
        let first = median(runs, || {
            black_box(GeodesicSolver::new(mesh, &options).unwrap().distance(mesh, &[0]).unwrap());
        });
        let mut solver = GeodesicSolver::new(mesh, &options).unwrap();
        solver.distance(mesh, &[0]).unwrap();
        solver.distance(mesh, &[1]).unwrap();
        let mut q = 1;
        let later = median(runs, || {
            q += 1;
            black_box(solver.distance(mesh, &[(q * 7919) % mesh.vertex_count()]).unwrap());
        });
        // 64 sources spread over the mesh: a refactorization of L with them held.
        let many = median(runs, || {
            q += 1;
            let sources: Vec<usize> = (0..64).map(|i| (q * 31 + i * 7919) % mesh.vertex_count()).collect();
            black_box(solver.distance(mesh, &sources).unwrap());
        });
        let h = polyddg::apps::geodesic::mean_edge_length(mesh);
        let heat =
            &sparse::diagonal(&dec::vertex_areas(mesh)) + &(&dec::laplacian(mesh, options.lambda).unwrap() * (options.time_factor * h * h));
        let analyse = median(runs, || {
            black_box(SparseCholesky::new(&heat).unwrap());
        });
        let mut factor = SparseCholesky::new(&heat).unwrap();
        let refactor = median(runs, || factor.refactor(&heat).unwrap());
        let b = vec![1.0; heat.rows()];
        let solve = median(runs, || {
            black_box(factor.solve(&b).unwrap());
        });
        println!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} |",
            mesh.vertex_count(),
            mesh.face_count(),
            ms(curvatures),
            ms(field),
            ms(first),
            ms(later),
            ms(many),
            ms(analyse),
            ms(refactor),
            ms(solve),
            factor.factor_nnz() as f64 / heat.rows() as f64
        );
    }
    interpolation_benchmarks(&meshes);
}

/// Interpolation (Fig. 1) from 8 spread vertices on the real meshes: the
/// first call, then new values at the same vertices, through both solvers.
fn interpolation_benchmarks(meshes: &[(String, PolyMesh)]) {
    use nalgebra::Vector3;
    use polyddg::apps::interpolation::{ScalarInterpolator, VectorInterpolator};
    use polyddg::solve::LinearSolver;
    println!("\n| real mesh (native) | V | scalars, first call | new values | vectors, first call | new vectors | multigrid: scalars, first call | new values | vectors, first call | new vectors |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, mesh) in meshes {
        let n = mesh.vertex_count();
        let runs = if n > 50_000 { 3 } else { 5 };
        let vertices: Vec<usize> = (0..8).map(|k| (k * 7919 * 13 + 17) % n).collect();
        let values = |step: usize| -> Vec<(usize, f64)> {
            vertices.iter().enumerate().map(|(k, &v)| (v, (k as f64 * 0.7).sin() + if k == 0 { 0.1 * step as f64 } else { 0.0 })).collect()
        };
        let vectors = |step: usize| -> Vec<(usize, Vector3<f64>)> {
            let turn = |k: usize| if k == 0 { 0.1 * step as f64 } else { 0.0 };
            vertices.iter().enumerate().map(|(k, &v)| (v, Vector3::new((k as f64 + turn(k)).cos(), (1.3 * k as f64).sin(), 0.4))).collect()
        };
        let mut cells = Vec::new();
        for solver in [LinearSolver::Auto, LinearSolver::Multigrid] {
            let first = median(runs, || {
                black_box(ScalarInterpolator::new(mesh, 1.0, solver).unwrap().interpolate(mesh, &values(0)).unwrap());
            });
            let mut scalars = ScalarInterpolator::new(mesh, 1.0, solver).unwrap();
            scalars.interpolate(mesh, &values(0)).unwrap();
            let mut step = 0;
            let again = median(runs, || {
                step += 1;
                black_box(scalars.interpolate(mesh, &values(step)).unwrap());
            });
            let first_vectors = median(runs, || {
                black_box(VectorInterpolator::new(mesh, 1.0, solver).unwrap().interpolate(mesh, &vectors(0)).unwrap());
            });
            let mut field = VectorInterpolator::new(mesh, 1.0, solver).unwrap();
            field.interpolate(mesh, &vectors(0)).unwrap();
            let again_vectors = median(runs, || {
                step += 1;
                black_box(field.interpolate(mesh, &vectors(step)).unwrap());
            });
            cells.extend([first, again, first_vectors, again_vectors].map(ms));
        }
        println!("| {name} | {n} | {} |", cells.join(" | "));
    }
}
