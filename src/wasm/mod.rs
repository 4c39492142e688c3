//! The WebAssembly bindings: thin conversions between typed arrays and the
//! crate's types, and from [`crate::Error`] to JavaScript `Error`s. No
//! mathematics lives here. Every entry point returns `Result`, so failures
//! reach JavaScript as thrown `Error`s and never as traps.
//!
//! Should a bug still panic, the hook installed at start-up records what and
//! where; the trap then reaches JavaScript as `RuntimeError: unreachable`,
//! which the package's `index.js` turns into an `Error` carrying that
//! message (from [`take_panic_message`]) and marks the object that saw it as
//! unusable, so later calls on it throw instead of trapping again.

mod convert;
mod experiments;
mod mesh;
mod solver;

pub use experiments::paper_experiment;
pub use mesh::Mesh;
pub use solver::{prepare_solver, solve_symmetric, PreparedSolver};
use wasm_bindgen::prelude::*;

thread_local! {
    /// The message of the last panic, until JavaScript takes it.
    static PANIC_MESSAGE: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Installs the panic hook (runs once, when the module is instantiated).
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into());
        let message = match info.location() {
            Some(l) => format!("{what} (at {}:{}:{})", l.file(), l.line(), l.column()),
            None => what,
        };
        web_sys::console::error_1(&JsValue::from_str(&format!("polyddg internal error: {message}")));
        // try_with: the thread-local may be gone if the panic came from its destructor.
        let _ = PANIC_MESSAGE.try_with(|slot| {
            if let Ok(mut slot) = slot.try_borrow_mut() {
                *slot = Some(message);
            }
        });
    }));
}

/// The message of the last internal panic (what and where), once; `undefined`
/// when there was none. For the package's error translation.
#[wasm_bindgen(js_name = takePanicMessage)]
pub fn take_panic_message() -> Option<String> {
    PANIC_MESSAGE.try_with(|slot| slot.try_borrow_mut().ok().and_then(|mut s| s.take())).ok().flatten()
}

/// Panics on purpose (the message names the caller's `what`), so that tests
/// can check that a panic reaches JavaScript as a readable `Error` and that
/// the module keeps working. Not part of the API.
#[doc(hidden)]
#[wasm_bindgen(js_name = __panicForTesting)]
pub fn panic_for_testing(what: &str) {
    panic!("deliberate test panic: {what}");
}

/// Size of the module's linear memory in bytes (it grows, never shrinks;
/// freed memory is reused). For monitoring memory use.
#[wasm_bindgen(js_name = wasmMemoryBytes)]
pub fn wasm_memory_bytes() -> f64 {
    (core::arch::wasm32::memory_size(0) * 65536) as f64
}
