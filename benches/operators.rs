//! Native benchmarks: OBJ loading, Laplacian assembly, SpMV against the memory
//! bandwidth bound, and PCG Poisson solves on quad and hexagon meshes of 10k,
//! 100k and 1M faces. Run with `cargo bench`; prints a Markdown table of
//! medians. `POLYDDG_BENCH_SIZES=10k,100k` restricts the sizes;
//! `POLYDDG_BENCH_ONLY=directional` runs only the §5–§7 table.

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
    println!("triad bandwidth: {bandwidth:.2} GB/s\n");
    println!("| mesh | V | F | OBJ load | Laplacian (first, with pattern) | Laplacian (again) | SpMV | SpMV vs bandwidth bound | PCG IC(0) Poisson 1e-8 (setup + solve) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    directional_benchmarks(&wanted);
    println!();
    if std::env::var("POLYDDG_BENCH_ONLY").is_ok_and(|v| v == "directional") {
        return;
    }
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

fn sizes_of(mesh: &PolyMesh) -> Vec<u32> {
    mesh.face_offsets().windows(2).map(|w| w[1] - w[0]).collect()
}
