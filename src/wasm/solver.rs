//! `solveSymmetric` and the `PreparedSolver` class: our preconditioned
//! conjugate gradient for any symmetric positive (semi-)definite CSR matrix,
//! with timings, progress callbacks and reuse.

use super::convert::{csr_from_js, index_array, js_error, now_ms, parse_options_with_keys, set};
use crate::solve::{
    build_preconditioner, check_symmetric, check_system, pcg_with, AmgOptions, PcgControl, PcgOptions, PcgSolution, PreconditionerKind,
    PreparedSolve, PreparedSolver as Prepared, Progress,
};
use crate::SolveError;
use js_sys::{Float64Array, Function, Object, Reflect};
use serde::Deserialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

const SOLVE_KEYS: &[&str] = &[
    "tolerance",
    "absoluteTolerance",
    "maxIterations",
    "preconditioner",
    "constantNullspace",
    "initialGuess",
    "onProgress",
    "progressEvery",
];
const PREPARE_KEYS: &[&str] = &["preconditioner", "blockSize"];
const RESOLVE_KEYS: &[&str] = &[
    "tolerance",
    "absoluteTolerance",
    "maxIterations",
    "constantNullspace",
    "initialGuess",
    "warmStart",
    "fixed",
    "onProgress",
    "progressEvery",
];

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct SolveOptions {
    tolerance: Option<f64>,
    absolute_tolerance: Option<f64>,
    max_iterations: Option<f64>,
    preconditioner: Option<String>,
    block_size: Option<u32>,
    constant_nullspace: bool,
    initial_guess: Option<Vec<f64>>,
    warm_start: Option<bool>,
    progress_every: Option<f64>,
}

/// Options that serde cannot read (functions, typed arrays kept as they are).
struct ObjectOptions {
    parsed: SolveOptions,
    on_progress: Option<Function>,
    fixed: Option<(Vec<u32>, Vec<f64>)>,
}

fn read_options(options: JsValue, known: &[&str], what: &str) -> Result<ObjectOptions, JsError> {
    if options.is_undefined() || options.is_null() {
        return Ok(ObjectOptions { parsed: SolveOptions::default(), on_progress: None, fixed: None });
    }
    let Some(object) = options.dyn_ref::<Object>() else {
        return Err(JsError::new(&format!("invalid {what}: expected an object")));
    };
    let copy = Object::assign(&Object::new(), object);
    let take = |key: &str| -> JsValue {
        let value = Reflect::get(&copy, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED);
        let _ = Reflect::delete_property(&copy, &JsValue::from_str(key));
        value
    };
    let on_progress = match take("onProgress") {
        v if v.is_undefined() || v.is_null() => None,
        v => Some(v.dyn_into::<Function>().map_err(|_| JsError::new(&format!("invalid {what}: onProgress must be a function")))?),
    };
    let fixed = match take("fixed") {
        v if v.is_undefined() || v.is_null() => None,
        v => {
            let part = |key: &str| Reflect::get(&v, &JsValue::from_str(key)).ok().filter(|p| p.is_object());
            let (Some(indices), Some(values)) = (part("indices"), part("values")) else {
                return Err(JsError::new(&format!("invalid {what}: fixed must be {{ indices, values }} (typed arrays or arrays)")));
            };
            Some((index_array(&indices, "fixed.indices")?, Float64Array::new(&values).to_vec()))
        }
    };
    if !known.contains(&"onProgress") && on_progress.is_some() || !known.contains(&"fixed") && fixed.is_some() {
        return Err(JsError::new(&format!("invalid {what}: unknown option (known: {})", known.join(", "))));
    }
    let parsed = parse_options_with_keys(copy.into(), known, what)?;
    Ok(ObjectOptions { parsed, on_progress, fixed })
}

fn preconditioner_kind(name: Option<&str>) -> Result<PreconditionerKind, JsError> {
    match name {
        None | Some("amg") => Ok(PreconditionerKind::Amg),
        Some("ic0") => Ok(PreconditionerKind::IncompleteCholesky),
        Some("jacobi") => Ok(PreconditionerKind::Jacobi),
        Some("none") => Ok(PreconditionerKind::None),
        Some(other) => Err(JsError::new(&format!("unknown preconditioner '{other}' (expected \"amg\", \"ic0\", \"jacobi\" or \"none\")"))),
    }
}

fn amg_options(block_size: Option<u32>) -> Result<AmgOptions, JsError> {
    match block_size {
        None | Some(1) => Ok(AmgOptions::default()),
        Some(2) => Ok(AmgOptions::vector()),
        Some(other) => Err(JsError::new(&format!("blockSize must be 1 (scalar) or 2 (vector Laplacian), got {other}"))),
    }
}

fn pcg_options(options: &SolveOptions) -> Result<PcgOptions, JsError> {
    let tolerance = options.tolerance.unwrap_or(1e-10);
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(JsError::new(&format!("tolerance must be a positive number, got {tolerance}")));
    }
    let max_iterations = match options.max_iterations {
        Some(m) if !(m >= 1.0 && m.fract() == 0.0) => {
            return Err(JsError::new(&format!("maxIterations must be a positive integer, got {m}")))
        }
        m => m.map(|m| m as usize),
    };
    let absolute_tolerance = options.absolute_tolerance.unwrap_or(0.0);
    if !(absolute_tolerance >= 0.0 && absolute_tolerance.is_finite()) {
        return Err(JsError::new(&format!("absoluteTolerance must be a non-negative number, got {absolute_tolerance}")));
    }
    Ok(PcgOptions { tolerance, absolute_tolerance, max_iterations, constant_nullspace: options.constant_nullspace })
}

fn progress_every(options: &SolveOptions) -> Result<usize, JsError> {
    match options.progress_every {
        None => Ok(10),
        Some(m) if m >= 1.0 && m.fract() == 0.0 => Ok(m as usize),
        Some(m) => Err(JsError::new(&format!("progressEvery must be a positive integer, got {m}"))),
    }
}

/// Calls `onProgress({ iteration, residual })`; a `false` return cancels; a
/// throw cancels and is reported.
struct ProgressBridge {
    callback: Option<Function>,
    thrown: Option<JsValue>,
}

impl ProgressBridge {
    fn call(&mut self, p: Progress) -> bool {
        let Some(callback) = &self.callback else { return true };
        let report = Object::new();
        set(&report, "iteration", &JsValue::from(p.iteration as u32));
        set(&report, "residual", &JsValue::from(p.residual));
        match callback.call1(&JsValue::NULL, &report) {
            Ok(v) => v.as_bool() != Some(false),
            Err(e) => {
                self.thrown = Some(e);
                false
            }
        }
    }

    fn error(&mut self, e: SolveError) -> JsError {
        match self.thrown.take() {
            Some(thrown) => {
                let message = thrown.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())).unwrap_or_else(|| format!("{thrown:?}"));
                JsError::new(&format!("the onProgress callback threw: {message}"))
            }
            None => js_error(e),
        }
    }
}

fn result_object(solution: &PcgSolution, setup_ms: f64, solve_ms: f64) -> JsValue {
    let result = Object::new();
    set(&result, "x", &Float64Array::from(&solution.x[..]).into());
    set(&result, "iterations", &JsValue::from(solution.iterations as u32));
    set(&result, "residual", &JsValue::from(solution.residual));
    set(&result, "setupMs", &JsValue::from(setup_ms));
    set(&result, "solveMs", &JsValue::from(solve_ms));
    result.into()
}

/// Solves a symmetric positive (semi-)definite system A x = b with our
/// preconditioned conjugate gradient (multigrid by default). Returns
/// `{ x, iterations, residual, setupMs, solveMs }`; throws when the solve
/// does not converge, is cancelled by `onProgress`, or the input is invalid.
#[wasm_bindgen(js_name = solveSymmetric)]
pub fn solve_symmetric(matrix: JsValue, rhs: &[f64], options: JsValue) -> Result<JsValue, JsError> {
    let a = csr_from_js(&matrix)?;
    let ObjectOptions { parsed, on_progress, .. } = read_options(options, SOLVE_KEYS, "solver options")?;
    let kind = preconditioner_kind(parsed.preconditioner.as_deref())?;
    let pcg = pcg_options(&parsed)?;
    let every = progress_every(&parsed)?;
    check_system(&a, rhs).map_err(js_error)?;
    check_symmetric(&a).map_err(js_error)?;
    let start = now_ms();
    let preconditioner = build_preconditioner(kind, &a, &AmgOptions::default()).map_err(js_error)?;
    let setup_ms = now_ms() - start;
    let mut bridge = ProgressBridge { callback: on_progress, thrown: None };
    let mut monitor = |p: Progress| bridge.call(p);
    let control = PcgControl { monitor: Some(&mut monitor), monitor_every: every, ..PcgControl::default() };
    let start = now_ms();
    let solution = pcg_with(&a, rhs, parsed.initial_guess.as_deref(), preconditioner.as_ref(), &pcg, control);
    let solve_ms = now_ms() - start;
    let solution = solution.map_err(|e| bridge.error(e))?;
    Ok(result_object(&solution, setup_ms, solve_ms))
}

/// A matrix with its preconditioner built once, for many solves: warm
/// starts from the previous solution, fixed values that may change from
/// solve to solve, progress callbacks. Create with `prepareSolver(A,
/// { preconditioner = "amg", blockSize = 1 })`; release with `free()`.
#[wasm_bindgen]
pub struct PreparedSolver {
    inner: Prepared,
    setup_ms: f64,
}

/// Builds a [`PreparedSolver`] for a symmetric positive (semi-)definite CSR
/// matrix. `blockSize: 2` selects the multigrid for 2V×2V vector Laplacians
/// (unknowns 2v, 2v + 1 per vertex).
#[wasm_bindgen(js_name = prepareSolver)]
pub fn prepare_solver(matrix: JsValue, options: JsValue) -> Result<PreparedSolver, JsError> {
    let a = csr_from_js(&matrix)?;
    let ObjectOptions { parsed, .. } = read_options(options, PREPARE_KEYS, "prepareSolver options")?;
    let kind = preconditioner_kind(parsed.preconditioner.as_deref())?;
    let amg = amg_options(parsed.block_size)?;
    let start = now_ms();
    let inner = Prepared::new(a, kind, &amg).map_err(js_error)?;
    Ok(PreparedSolver { inner, setup_ms: now_ms() - start })
}

#[wasm_bindgen]
impl PreparedSolver {
    /// Milliseconds spent building the preconditioner.
    #[wasm_bindgen(getter, js_name = setupMs)]
    pub fn setup_ms(&self) -> f64 {
        self.setup_ms
    }

    /// Number of unknowns.
    #[wasm_bindgen(getter)]
    pub fn rows(&self) -> usize {
        self.inner.matrix().rows()
    }

    /// How many times the preconditioner was built (rebuilt when the fixed set changes a lot).
    #[wasm_bindgen(getter)]
    pub fn builds(&self) -> usize {
        self.inner.builds()
    }

    /// Adds `shift` (n values) to the matrix diagonal, keeping the
    /// preconditioner (still valid; a few more iterations the further A moves).
    #[wasm_bindgen(js_name = shiftDiagonal)]
    pub fn shift_diagonal(&mut self, shift: &[f64]) -> Result<(), JsError> {
        self.inner.shift_diagonal(shift).map_err(js_error)
    }

    /// Rebuilds the preconditioner for the current matrix (after large shifts).
    pub fn rebuild(&mut self) -> Result<(), JsError> {
        let start = now_ms();
        self.inner.rebuild().map_err(js_error)?;
        self.setup_ms = now_ms() - start;
        Ok(())
    }

    /// Solves A x = b. Options: `{ tolerance = 1e-10, absoluteTolerance,
    /// maxIterations, constantNullspace, initialGuess, warmStart = true,
    /// fixed: { indices, values }, onProgress, progressEvery = 10 }`.
    /// Returns `{ x, iterations, residual, setupMs, solveMs }`; setupMs is the
    /// time spent rebuilding the preconditioner for a new fixed set (usually 0).
    pub fn solve(&mut self, rhs: &[f64], options: JsValue) -> Result<JsValue, JsError> {
        let ObjectOptions { parsed, on_progress, fixed } = read_options(options, RESOLVE_KEYS, "solve options")?;
        let pcg = pcg_options(&parsed)?;
        let every = progress_every(&parsed)?;
        let n = self.rows();
        if rhs.len() != n {
            return Err(JsError::new(&format!("the right-hand side has length {}, expected {n}", rhs.len())));
        }
        let fixed = match fixed {
            None => None,
            Some((indices, values)) => {
                if indices.len() != values.len() {
                    return Err(JsError::new(&format!("fixed has {} indices but {} values", indices.len(), values.len())));
                }
                let mut slots = vec![None; n];
                for (&i, &v) in indices.iter().zip(&values) {
                    if i as usize >= n || !v.is_finite() {
                        return Err(JsError::new(&format!("fixed entry {i} = {v} is out of range (n = {n}) or not finite")));
                    }
                    slots[i as usize] = Some(v);
                }
                Some(slots)
            }
        };
        let mask: Vec<bool> = match &fixed {
            Some(slots) => slots.iter().map(Option::is_some).collect(),
            None => vec![false; n],
        };
        let start = now_ms();
        self.inner.prepare_for(&mask).map_err(js_error)?;
        let setup_ms = now_ms() - start;
        let mut bridge = ProgressBridge { callback: on_progress, thrown: None };
        let mut monitor = |p: Progress| bridge.call(p);
        let request = PreparedSolve {
            fixed: fixed.as_deref(),
            initial_guess: parsed.initial_guess.as_deref(),
            cold: parsed.warm_start == Some(false),
            monitor: Some(&mut monitor),
            monitor_every: every,
        };
        let start = now_ms();
        let solution = self.inner.solve_with(rhs, &pcg, request);
        let elapsed = now_ms() - start;
        let solution = solution.map_err(|e| bridge.error(e))?;
        Ok(result_object(&solution, setup_ms, elapsed))
    }
}
