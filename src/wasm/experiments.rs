//! The paper's experiments ([`crate::experiments`]) for JavaScript, so that a
//! reader can rerun them in a browser: `paperExperiment(name)`.

use super::convert::{js_error, set};
use crate::experiments::{self, standard, Series, TriangulationComparison};
use js_sys::{Array, Object};
use wasm_bindgen::prelude::*;

fn numbers<T: Copy + Into<f64>>(values: &[T]) -> JsValue {
    values.iter().map(|&v| JsValue::from_f64(v.into())).collect::<Array>().into()
}

/// `{ family, resolution, error, faces, slope }`.
fn series_to_js(s: &Series) -> JsValue {
    let object = Object::new();
    set(&object, "family", &JsValue::from_str(&s.family));
    set(&object, "resolution", &numbers(&s.resolution));
    set(&object, "error", &numbers(&s.error));
    set(&object, "faces", &numbers(&s.faces.iter().map(|&f| f as f64).collect::<Vec<_>>()));
    set(&object, "slope", &JsValue::from_f64(s.slope()));
    object.into()
}

/// `{ faces, polygons, fanTriangles }`.
fn comparison_to_js(c: &TriangulationComparison) -> JsValue {
    let object = Object::new();
    set(&object, "faces", &JsValue::from_f64(c.faces as f64));
    set(&object, "polygons", &JsValue::from_f64(c.polygons));
    set(&object, "fanTriangles", &JsValue::from_f64(c.fan_triangles));
    object.into()
}

/// An experiment's measurements and what the paper reports.
struct ExperimentOut {
    name: &'static str,
    title: &'static str,
    measure: &'static str,
    paper: &'static str,
    /// The smallest rate each series must reach (as the acceptance tests assert).
    required_slopes: Vec<f64>,
    series: Vec<Series>,
    comparisons: Vec<TriangulationComparison>,
}

impl ExperimentOut {
    fn to_js(&self) -> JsValue {
        let object = Object::new();
        for (key, value) in [("name", self.name), ("title", self.title), ("measure", self.measure), ("paper", self.paper)] {
            set(&object, key, &JsValue::from_str(value));
        }
        set(&object, "requiredSlopes", &numbers(&self.required_slopes));
        set(&object, "series", &self.series.iter().map(series_to_js).collect::<Array>().into());
        set(&object, "comparisons", &self.comparisons.iter().map(comparison_to_js).collect::<Array>().into());
        object.into()
    }
}

/// Runs one of the paper's §7.1 experiments at the refinements of the
/// acceptance tests: `"fig2-mean-curvature"`, `"fig3-gradient"`,
/// `"fig3-covariant-derivative"`, `"fig4-poisson"` or `"fig8-shape-operator"`.
#[wasm_bindgen(js_name = paperExperiment)]
pub fn paper_experiment(name: &str) -> Result<JsValue, JsError> {
    let out = match name {
        "fig2-mean-curvature" => ExperimentOut {
            name: "fig2-mean-curvature",
            title: "Fig. 2: mean curvature on a hexagonal torus",
            measure: "L∞ error of the vertex mean curvature, polygons against their fan triangulation",
            paper: "0.2 on polygons against 2.3 and 6.1 on two triangulations",
            required_slopes: vec![],
            series: vec![],
            comparisons: experiments::fig2_mean_curvature(&standard::HEXAGONAL_TORI).map_err(js_error)?,
        },
        "fig3-gradient" => ExperimentOut {
            name: "fig3-gradient",
            title: "Fig. 3 (top): gradient",
            measure: "area-weighted L2 error of the gradient of sin(4πx) cos(4πy) on unit-square grids",
            paper: "at least first order on every tessellation",
            required_slopes: standard::GRADIENT_RATES.to_vec(),
            series: experiments::fig3_gradient(&standard::GRADIENT_LEVELS),
            comparisons: vec![],
        },
        "fig3-covariant-derivative" => ExperimentOut {
            name: "fig3-covariant-derivative",
            title: "Fig. 3 (bottom): covariant derivative",
            measure: "area-weighted L2 error of the covariant derivative of √(1−z²)[−y, x, 0] on unit spheres",
            paper: "at least first order",
            required_slopes: standard::COVARIANT_RATES.to_vec(),
            series: experiments::fig3_covariant_derivative(&standard::COVARIANT_QUADS, &standard::COVARIANT_LEVELS).map_err(js_error)?,
            comparisons: vec![],
        },
        "fig4-poisson" => ExperimentOut {
            name: "fig4-poisson",
            title: "Fig. 4: Poisson on the sphere",
            measure: "L2 error of L u = a ⊙ Y against Y/20, Y = (x²−y²)(7z²−1), λ = 1",
            paper: "second order",
            required_slopes: vec![standard::POISSON_RATE; 2],
            series: experiments::fig4_poisson(&experiments::sphere_families(&standard::POISSON_QUADS, &standard::POISSON_HEXAGONS), 1.0)
                .map_err(js_error)?,
            comparisons: vec![],
        },
        "fig8-shape-operator" => {
            let mut all = Vec::new();
            let mut required = Vec::new();
            for (tiling, bound) in standard::SHAPE_RATES {
                let (mean, gaussian) = experiments::fig8_shape_operator(tiling, &standard::SHAPE_REFINEMENTS).map_err(js_error)?;
                all.push(mean);
                all.push(gaussian);
                required.extend([bound, bound]);
            }
            ExperimentOut {
                name: "fig8-shape-operator",
                title: "Fig. 8: shape operator on tori",
                measure: "area-weighted L2 errors of the face mean and Gaussian curvature of the shape operator (Eq. 23)",
                paper: "about 1 on triangles, about 2 on polygons",
                required_slopes: required,
                series: all,
                comparisons: vec![],
            }
        }
        other => {
            return Err(JsError::new(&format!(
                "unknown experiment '{other}' (expected fig2-mean-curvature, fig3-gradient, fig3-covariant-derivative, fig4-poisson or fig8-shape-operator)"
            )))
        }
    };
    Ok(out.to_js())
}
