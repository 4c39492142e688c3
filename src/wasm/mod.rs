//! The WebAssembly bindings: thin conversions between typed arrays and the
//! crate's types, and from [`crate::Error`] to JavaScript `Error`s. No
//! mathematics lives here. Every entry point returns `Result`, so failures
//! reach JavaScript as thrown `Error`s and never as traps.

mod convert;
mod mesh;
mod solver;

pub use mesh::Mesh;
pub use solver::{prepare_solver, solve_symmetric, PreparedSolver};
use wasm_bindgen::prelude::*;

/// Size of the module's linear memory in bytes (it grows, never shrinks;
/// freed memory is reused). For monitoring memory use.
#[wasm_bindgen(js_name = wasmMemoryBytes)]
pub fn wasm_memory_bytes() -> f64 {
    (core::arch::wasm32::memory_size(0) * 65536) as f64
}
