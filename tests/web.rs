//! The wasm bindings in headless Chromium (`wasm-pack test --headless --chrome -- --test web`).
#![cfg(target_arch = "wasm32")]

use js_sys::{Float64Array, Reflect, Uint32Array};
use polyddg::wasm::{prepare_solver, solve_symmetric, Mesh};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

mod common;

const SPOT: &str = include_str!("../meshes/spot_control_mesh.obj");

fn field(object: &JsValue, key: &str) -> JsValue {
    Reflect::get(object, &JsValue::from_str(key)).unwrap()
}

fn message(e: wasm_bindgen::JsError) -> String {
    let value: JsValue = e.into();
    value.dyn_into::<js_sys::Error>().unwrap().message().into()
}

#[wasm_bindgen_test]
fn loads_an_obj_and_keeps_its_polygons() {
    let mesh = Mesh::from_obj(SPOT).unwrap();
    assert_eq!((mesh.vertex_count(), mesh.face_count(), mesh.edge_count()), (188, 180, 366));
    assert_eq!(mesh.face_sizes().iter().filter(|&&n| n == 5).count(), 16);
    assert_eq!(mesh.positions().len(), 3 * 188);
    let total: f64 = mesh.vertex_areas().unwrap().iter().sum();
    let faces: f64 = mesh.face_areas().unwrap().iter().sum();
    assert!((total - faces).abs() < 1e-12 * faces);
}

#[wasm_bindgen_test]
fn laplacian_is_symmetric_with_zero_row_sums() {
    let mesh = Mesh::from_obj(SPOT).unwrap();
    let l = mesh.laplacian(None).unwrap();
    let n = field(&l, "rows").as_f64().unwrap() as usize;
    assert_eq!(n, 188);
    let indptr = Uint32Array::new(&field(&l, "indptr")).to_vec();
    let indices = Uint32Array::new(&field(&l, "indices")).to_vec();
    let values = Float64Array::new(&field(&l, "values")).to_vec();
    let mut dense = vec![0.0; n * n];
    for row in 0..n {
        let sum: f64 = values[indptr[row] as usize..indptr[row + 1] as usize].iter().sum();
        assert!(sum.abs() < 1e-12);
        for k in indptr[row] as usize..indptr[row + 1] as usize {
            dense[row * n + indices[k] as usize] = values[k];
        }
    }
    for i in 0..n {
        for j in 0..n {
            assert_eq!(dense[i * n + j], dense[j * n + i]);
        }
    }
}

#[wasm_bindgen_test]
fn mean_curvature_of_a_hexagon_sphere_is_about_one() {
    let text = polyddg::write_obj(&polyddg::generate::hexagon_sphere(3));
    let mesh = Mesh::from_obj(&text).unwrap();
    let h = mesh.mean_curvature(Some(1.0)).unwrap();
    let areas = mesh.vertex_areas().unwrap();
    let mean = h.iter().zip(&areas).map(|(h, a)| h * a).sum::<f64>() / areas.iter().sum::<f64>();
    assert!((mean - 1.0).abs() < 0.01, "mean H = {mean}");
}

#[wasm_bindgen_test]
fn errors_are_thrown_as_messages_and_everything_keeps_working() {
    let good = Mesh::from_obj(SPOT).unwrap();
    let bad = Mesh::from_obj("v 0 0 0\nv 1 0 0\nf 1 2 3\n").err().unwrap();
    assert_eq!(message(bad), "line 3: face refers to vertex 3, but only 2 vertices are defined");
    let arrays = Mesh::from_arrays(&[0.0; 8], &[3], &[0, 1, 2]).err().unwrap();
    assert!(message(arrays).contains("not a multiple of 3"));
    // Face sizes whose 32-bit sum wraps around to the given length must be rejected, not panic.
    let huge = Mesh::from_arrays(&[0.0; 9], &[1 << 31, 1 << 31], &[]).err().unwrap();
    assert!(message(huge).contains("face sizes add up to"));
    assert!(message(good.laplacian(Some(-1.0)).err().unwrap()).contains("lambda"));
    // The instance and the earlier mesh still work.
    assert_eq!(good.mean_curvature(None).unwrap().len(), 188);
    let again = Mesh::from_obj(SPOT).unwrap();
    assert_eq!(again.vertex_count(), 188);
}

#[wasm_bindgen_test]
fn solve_symmetric_solves_a_poisson_problem_and_reports_failures() {
    let mesh = Mesh::from_obj(SPOT).unwrap();
    let l = mesh.laplacian(None).unwrap();
    let areas = mesh.vertex_areas().unwrap();
    let p = mesh.positions();
    let b: Vec<f64> = (0..188).map(|v| areas[v] * p[3 * v + 1]).collect();
    let options = js_sys::Object::new();
    Reflect::set(&options, &"constantNullspace".into(), &JsValue::TRUE).unwrap();
    let result = solve_symmetric(l.clone(), &b, options.into()).unwrap();
    assert!(field(&result, "residual").as_f64().unwrap() <= 1e-10);
    assert!(field(&result, "iterations").as_f64().unwrap() > 0.0);
    let capped = js_sys::Object::new();
    Reflect::set(&capped, &"maxIterations".into(), &JsValue::from(2)).unwrap();
    Reflect::set(&capped, &"preconditioner".into(), &"jacobi".into()).unwrap();
    Reflect::set(&capped, &"constantNullspace".into(), &JsValue::TRUE).unwrap();
    assert!(message(solve_symmetric(l.clone(), &b, capped.into()).err().unwrap()).contains("did not converge"));
    assert!(message(solve_symmetric(l.clone(), &b[1..], JsValue::UNDEFINED).err().unwrap()).contains("right-hand side has length 187"));
    assert!(message(solve_symmetric(JsValue::from(3), &b, JsValue::UNDEFINED).err().unwrap()).contains("must be an object"));
    let unknown = js_sys::Object::new();
    Reflect::set(&unknown, &"preconditioner".into(), &"magic".into()).unwrap();
    assert!(message(solve_symmetric(l, &b, unknown.into()).err().unwrap()).contains("unknown preconditioner"));
}

#[wasm_bindgen_test]
fn direction_fields_and_geodesics_run_in_the_browser() {
    let text = polyddg::write_obj(&polyddg::generate::cube_sphere(6));
    let mesh = Mesh::from_obj(&text).unwrap();
    let options = js_sys::Object::new();
    Reflect::set(&options, &"degree".into(), &JsValue::from(4)).unwrap();
    let directions = mesh.smoothest_direction_field(options.into()).unwrap();
    assert_eq!(directions.len(), 3 * mesh.vertex_count());
    let singular = mesh.direction_field_singularities(&directions, 4).unwrap();
    let indices = Float64Array::new(&field(&singular, "indices")).to_vec();
    assert!((indices.iter().sum::<f64>() - 2.0).abs() < 1e-9, "Poincaré–Hopf: {indices:?}");
    let d = mesh.geodesic_distance(&[0], JsValue::UNDEFINED).unwrap();
    assert_eq!(d[0], 0.0);
    assert!(d.iter().all(|&x| (-1e-9..3.3).contains(&x)));
    let bad = js_sys::Object::new();
    Reflect::set(&bad, &"timeFactor".into(), &JsValue::from(-1)).unwrap();
    assert!(message(mesh.geodesic_distance(&[0], bad.into()).err().unwrap()).contains("time factor"));
}

#[wasm_bindgen_test]
fn prepared_solver_reuses_its_multigrid_and_reports_progress() {
    let mesh = Mesh::from_obj(include_str!("../meshes/spot_quadrangulated.obj")).unwrap();
    let l = mesh.laplacian(None).unwrap();
    let areas = mesh.vertex_areas().unwrap();
    let b: Vec<f64> = areas.iter().enumerate().map(|(v, a)| a * (v as f64 * 0.01).sin()).collect();
    let mut solver = prepare_solver(l, JsValue::UNDEFINED).unwrap();
    let options = js_sys::Object::new();
    let fixed = js_sys::Object::new();
    Reflect::set(&fixed, &"indices".into(), &Uint32Array::from(&[0u32, 500][..])).unwrap();
    Reflect::set(&fixed, &"values".into(), &Float64Array::from(&[0.0, 1.0][..])).unwrap();
    Reflect::set(&options, &"fixed".into(), &fixed).unwrap();
    let calls = js_sys::Array::new();
    let callback = js_sys::Function::new_with_args("calls, p", "calls.push(p.iteration); return true;").bind1(&JsValue::NULL, &calls);
    Reflect::set(&options, &"onProgress".into(), &callback).unwrap();
    Reflect::set(&options, &"progressEvery".into(), &JsValue::from(1)).unwrap();
    let first = solver.solve(&b, options.clone().into()).unwrap();
    let iterations = field(&first, "iterations").as_f64().unwrap();
    assert!(field(&first, "residual").as_f64().unwrap() <= 1e-10 && iterations < 60.0);
    assert_eq!(calls.length() as f64, iterations, "one report per iteration, from 0, until convergence");
    assert_eq!(Float64Array::new(&field(&first, "x")).get_index(500), 1.0);
    let again = solver.solve(&b, options.into()).unwrap();
    assert_eq!(field(&again, "iterations").as_f64(), Some(0.0), "the same problem again starts at its solution");
    assert!(message(solver.solve(&b[1..], JsValue::UNDEFINED).unwrap_err()).contains("right-hand side has length"));
}

/// The sparse Cholesky factor in WebAssembly, whose real 4 × 4 tiles are
/// written with SIMD instructions (the native tests run the plain loop):
/// exact solves of a real and of a complex (Hermitian) mesh matrix.
#[wasm_bindgen_test]
fn sparse_cholesky_solves_to_rounding_in_webassembly() {
    use polyddg::solve::SparseCholesky;
    use polyddg::sparse::diagonal;
    let mesh = polyddg::generate::cube_sphere(24);
    let areas = polyddg::dec::vertex_areas(&mesh);
    let heat = &diagonal(&areas) + &(&polyddg::dec::laplacian(&mesh, 1.0).unwrap() * 0.01);
    let connection = polyddg::vector::Connection::levi_civita(&mesh).unwrap();
    let doubled: Vec<f64> = areas.iter().flat_map(|&a| [a, a]).collect();
    let vector = &polyddg::vector::vector_laplacian(&mesh, &connection, 1.0, 4).unwrap() + &diagonal(&doubled);
    // Measured 4.9e-16 and 1.6e-15.
    for (name, a, complex, bound) in [("heat operator", heat, false, 1e-15), ("vector Laplacian + M", vector, true, 3e-15)] {
        let factor = SparseCholesky::new(&a).unwrap();
        assert_eq!(factor.is_complex(), complex, "{name}");
        let b: Vec<f64> = (0..a.rows()).map(|i| ((i * 37) % 101) as f64 / 50.0 - 1.0).collect();
        let x = factor.solve(&b).unwrap();
        let residual = common::relative_residual(&a, &x, &b);
        web_sys::console::log_1(&format!("{name}: n = {}, residual {residual:.1e}", a.rows()).into());
        assert!(residual < bound, "{name}: relative residual {residual}");
    }
}
