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

/// Deserializes an options object into `T` (its defaults for `undefined` or
/// `null`), rejecting keys that are not among `T`'s fields: serde-wasm-bindgen
/// reads only the fields it knows, so a misspelt option would otherwise pass
/// silently. The field names come from `T`'s own `Deserialize` (see
/// [`field_names`]), so every options struct is checked by this one path.
pub(crate) fn parse_options<T: serde::de::DeserializeOwned + Default>(options: JsValue, what: &str) -> Result<T, JsError> {
    if options.is_undefined() || options.is_null() {
        return Ok(T::default());
    }
    parse_options_with_keys(options, field_names::<T>(), what)
}

/// [`parse_options`] with the accepted keys given (for options structs
/// shared by calls that accept different subsets).
pub(crate) fn parse_options_with_keys<T: serde::de::DeserializeOwned>(options: JsValue, known: &[&str], what: &str) -> Result<T, JsError> {
    let Some(object) = options.dyn_ref::<Object>().filter(|_| !js_sys::Array::is_array(&options)) else {
        return Err(JsError::new(&format!("invalid {what}: expected an object, got {}", describe(&options))));
    };
    reject_unknown_keys(object, known, what, "option")?;
    serde_wasm_bindgen::from_value(options).map_err(|e| JsError::new(&format!("invalid {what}: {e}")))
}

/// An `Error` naming the first key of `object` that is not in `known`.
pub(crate) fn reject_unknown_keys(object: &Object, known: &[&str], what: &str, kind: &str) -> Result<(), JsError> {
    match Object::keys(object).iter().filter_map(|k| k.as_string()).find(|k| !known.contains(&k.as_str())) {
        Some(key) => Err(JsError::new(&format!("invalid {what}: unknown {kind} '{key}' (known: {})", known.join(", ")))),
        None => Ok(()),
    }
}

/// Checks the objects of an array option (e.g. direction constraints) for
/// unknown keys with [`field_names`] of `T`, their element type.
pub(crate) fn reject_unknown_element_keys<T: serde::de::DeserializeOwned>(array: &JsValue, what: &str) -> Result<(), JsError> {
    if !js_sys::Array::is_array(array) {
        return Ok(());
    }
    for (i, element) in js_sys::Array::from(array).iter().enumerate() {
        if let Some(object) = element.dyn_ref::<Object>() {
            reject_unknown_keys(object, field_names::<T>(), &format!("{what} [{i}]"), "key")?;
        }
    }
    Ok(())
}

/// A short description of a JS value's type for error messages.
fn describe(value: &JsValue) -> String {
    match value.js_typeof().as_string().as_deref() {
        Some("object") if js_sys::Array::is_array(value) => "an array".into(),
        Some(t) => format!("a {t}"),
        None => "a value".into(),
    }
}

/// The (renamed) field names of a struct that derives `Deserialize`, read
/// from the list serde's derive passes to `deserialize_struct`.
pub(crate) fn field_names<T: serde::de::DeserializeOwned>() -> &'static [&'static str] {
    let names = std::cell::Cell::new(&[][..]);
    let _ = T::deserialize(FieldProbe(&names));
    names.get()
}

/// A deserializer that only records the fields a struct asks for.
struct FieldProbe<'a>(&'a std::cell::Cell<&'static [&'static str]>);

/// The probe's way of stopping a deserialization it has read enough of.
#[derive(Debug)]
struct ProbeDone;

impl std::fmt::Display for ProbeDone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("field names probed")
    }
}

impl std::error::Error for ProbeDone {}

impl serde::de::Error for ProbeDone {
    fn custom<M: std::fmt::Display>(_: M) -> Self {
        ProbeDone
    }
}

impl<'de> serde::Deserializer<'de> for FieldProbe<'_> {
    type Error = ProbeDone;

    fn deserialize_any<V: serde::de::Visitor<'de>>(self, _: V) -> Result<V::Value, ProbeDone> {
        Err(ProbeDone)
    }

    fn deserialize_struct<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, ProbeDone> {
        self.0.set(fields);
        Err(ProbeDone)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit unit_struct
        newtype_struct seq tuple tuple_struct map enum identifier ignored_any
    }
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
