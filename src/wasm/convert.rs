//! Conversions between JavaScript values and the crate's types: CSR matrix
//! objects, option objects (with unknown keys rejected), flat vector arrays,
//! and errors.

use crate::sparse::csr_from_raw;
use crate::Csr;
use js_sys::{Float64Array, Object, Reflect, Uint32Array};
use nalgebra::Vector3;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

pub(crate) fn js_error(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

pub(crate) fn set(object: &Object, key: &str, value: &JsValue) {
    // Setting a property on a fresh plain object cannot fail.
    let _ = Reflect::set(object, &JsValue::from_str(key), value);
}

/// A CSR matrix as a plain JS object `{ rows, cols, indptr, indices, values }`.
pub(crate) fn csr_to_js(a: &Csr) -> JsValue {
    let object = Object::new();
    set(&object, "rows", &JsValue::from(a.rows() as u32));
    set(&object, "cols", &JsValue::from(a.cols() as u32));
    set(&object, "indptr", &Uint32Array::from(a.indptr().raw_storage()).into());
    set(&object, "indices", &Uint32Array::from(a.indices()).into());
    set(&object, "values", &Float64Array::from(a.data()).into());
    object.into()
}

fn get(object: &JsValue, key: &str) -> Result<JsValue, JsError> {
    if !object.is_object() {
        return Err(JsError::new("the matrix must be an object { rows, cols, indptr, indices, values }"));
    }
    let value = Reflect::get(object, &JsValue::from_str(key)).map_err(|_| JsError::new(&format!("cannot read the matrix's '{key}'")))?;
    if value.is_undefined() || value.is_null() {
        return Err(JsError::new(&format!("the matrix has no '{key}' (expected {{ rows, cols, indptr, indices, values }})")));
    }
    Ok(value)
}

fn dimension(object: &JsValue, key: &str) -> Result<usize, JsError> {
    let value = get(object, key)?.as_f64().ok_or_else(|| JsError::new(&format!("the matrix's '{key}' must be a number")))?;
    if value < 0.0 || value.fract() != 0.0 || value > u32::MAX as f64 {
        return Err(JsError::new(&format!("the matrix's '{key}' must be a non-negative integer, got {value}")));
    }
    Ok(value as usize)
}

/// An array of indices: a `Uint32Array` as it is, or any array-like whose
/// every element is an integer in 0..2³² (a plain array with -1, 1.5 or NaN
/// is refused rather than wrapped or truncated as a typed-array copy would).
pub(crate) fn index_array(value: &JsValue, what: &str) -> Result<Vec<u32>, JsError> {
    if let Some(typed) = value.dyn_ref::<Uint32Array>() {
        return Ok(typed.to_vec());
    }
    if !value.is_object() {
        return Err(JsError::new(&format!("{what} must be a Uint32Array or an array of indices")));
    }
    let values = Float64Array::new(value).to_vec();
    if let Some((k, v)) = values.iter().enumerate().find(|(_, v)| !(v.fract() == 0.0 && **v >= 0.0 && **v <= u32::MAX as f64)) {
        return Err(JsError::new(&format!("{what}[{k}] = {v} is not a valid index (a non-negative integer below 2^32)")));
    }
    Ok(values.into_iter().map(|v| v as u32).collect())
}

/// Reads `{ rows, cols, indptr, indices, values }` into a validated CSR matrix.
pub(crate) fn csr_from_js(object: &JsValue) -> Result<Csr, JsError> {
    let (rows, cols) = (dimension(object, "rows")?, dimension(object, "cols")?);
    let indptr = index_array(&get(object, "indptr")?, "indptr")?;
    let indices = index_array(&get(object, "indices")?, "indices")?;
    let values = Float64Array::new(&get(object, "values")?).to_vec();
    csr_from_raw((rows, cols), indptr, indices, values).map_err(|e| JsError::new(&format!("invalid CSR matrix: {e}")))
}

/// Deserializes an options object, rejecting keys not in `known` (serde-wasm-bindgen
/// only reads the fields it knows, so a misspelt option would pass silently).
pub(crate) fn parse_options<T: serde::de::DeserializeOwned>(options: JsValue, known: &[&str], what: &str) -> Result<T, JsError> {
    if let Some(object) = options.dyn_ref::<Object>() {
        if let Some(key) = Object::keys(object).iter().filter_map(|k| k.as_string()).find(|k| !known.contains(&k.as_str())) {
            return Err(JsError::new(&format!("invalid {what}: unknown option '{key}' (known: {})", known.join(", "))));
        }
    }
    serde_wasm_bindgen::from_value(options).map_err(|e| JsError::new(&format!("invalid {what}: {e}")))
}

pub(crate) fn flatten(vectors: &[Vector3<f64>]) -> Vec<f64> {
    vectors.iter().flat_map(|v| [v.x, v.y, v.z]).collect()
}

pub(crate) fn vectors_from(values: &[f64], count: usize, what: &str) -> Result<Vec<Vector3<f64>>, JsError> {
    if values.len() != 3 * count {
        return Err(JsError::new(&format!("{what}: expected 3 values per vertex ({}), got {}", 3 * count, values.len())));
    }
    Ok(values.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])).collect())
}

/// Milliseconds from `performance.now()` (browsers, workers and Node), or
/// `Date.now()` where there is no `performance`.
pub(crate) fn now_ms() -> f64 {
    let global = js_sys::global();
    if let Ok(performance) = Reflect::get(&global, &JsValue::from_str("performance")) {
        if let Ok(now) = Reflect::get(&performance, &JsValue::from_str("now")) {
            if let Some(now) = now.dyn_ref::<js_sys::Function>() {
                if let Some(t) = now.call0(&performance).ok().and_then(|t| t.as_f64()) {
                    return t;
                }
            }
        }
    }
    js_sys::Date::now()
}
