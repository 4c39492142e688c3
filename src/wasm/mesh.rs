//! The `Mesh` class: a polygon mesh with its operators and applications.

use super::convert::{csr_to_js, flatten, js_error, parse_options, set, vectors_from};
use crate::apps::direction_field::{self, DirectionFieldOptions, DirectionFieldSolver};
use crate::apps::geodesic::{self, GeodesicOptions};
use crate::apps::{contours, curvature, editing, interpolation, level_set, parameterization, streamlines};
use crate::vector::{self, Connection, TangentFrames};
use crate::{dec, shape, PolyMesh, DEFAULT_LAMBDA};
use js_sys::{Float64Array, Object, Uint32Array};
use nalgebra::Vector3;
use serde::Deserialize;
use wasm_bindgen::prelude::*;

/// A polygon mesh and its operators. Create with `Mesh.fromObj` or
/// `Mesh.fromArrays`; release with `free()`.
#[wasm_bindgen]
pub struct Mesh {
    inner: PolyMesh,
    /// The mesh the operators, curvatures and geometric queries work on, and
    /// the factor its coordinates were divided by: `None` and 1 when the
    /// largest coordinate is within [`crate::mesh::SAFE_COORDINATES`], else a
    /// copy scaled by a power of two ([`PolyMesh::at_safe_scale`]), built on
    /// first use. Squares of lengths and areas computed at the mesh's own
    /// scale would leave double range beyond about 1e±75.
    safe: std::cell::OnceCell<(Option<PolyMesh>, f64)>,
    /// The Levi-Civita connection, built on first use (a mesh never changes).
    connection: std::cell::OnceCell<Connection>,
    /// Normals and frames alone, for what needs no transport (face
    /// curvatures), until the connection is built and takes them over:
    /// building the whole connection there would almost double the memory.
    frames: std::cell::RefCell<Option<TangentFrames>>,
    /// The last direction-field solver (its degree and λ), kept so that
    /// re-solving with new constraints reuses the multigrid hierarchy.
    field_solver: std::cell::RefCell<Option<DirectionFieldSolver>>,
    /// Curvatures and gradients for contours, built on first use.
    contours: std::cell::OnceCell<contours::ContourExtractor>,
    /// The last Poisson editor (its options), kept so that editing again
    /// reuses the multigrid hierarchy and warm-starts.
    editor: std::cell::RefCell<Option<editing::PoissonEditor>>,
    /// The last geodesic solver (its time factor and λ), kept so that later
    /// queries reuse its operators, factor and multigrid hierarchy.
    geodesic: std::cell::RefCell<Option<geodesic::GeodesicSolver>>,
    /// The last scalar and vector interpolators (their λ and solver), kept
    /// so that new values at the same vertices cost a solve.
    scalar_interpolator: std::cell::RefCell<Option<interpolation::ScalarInterpolator>>,
    vector_interpolator: std::cell::RefCell<Option<interpolation::VectorInterpolator>>,
}

/// A mutable borrow of one of the mesh's caches, or an `Error` (never a
/// panic) when an earlier call that failed internally left it borrowed.
fn borrow<T>(cell: &std::cell::RefCell<T>) -> Result<std::cell::RefMut<'_, T>, JsError> {
    cell.try_borrow_mut().map_err(|_| JsError::new("this mesh's cached state is in use by an interrupted call; create the mesh again"))
}

impl Mesh {
    fn wrap(inner: PolyMesh) -> Mesh {
        Mesh {
            inner,
            safe: Default::default(),
            connection: Default::default(),
            frames: Default::default(),
            field_solver: Default::default(),
            contours: Default::default(),
            editor: Default::default(),
            geodesic: Default::default(),
            scalar_interpolator: Default::default(),
            vector_interpolator: Default::default(),
        }
    }

    /// The mesh at a safe scale and the factor its coordinates were divided
    /// by (see `safe`): results computed on it are scaled back by that
    /// factor's power, their units' ([`scaled_back`]).
    fn safe(&self) -> Result<(&PolyMesh, f64), JsError> {
        let (copy, factor) = match self.safe.get() {
            Some(kept) => kept,
            None => {
                let (mesh, factor) = self.inner.at_safe_scale().map_err(js_error)?;
                let copy = match mesh {
                    std::borrow::Cow::Owned(copy) => Some(copy),
                    std::borrow::Cow::Borrowed(_) => None,
                };
                self.safe.get_or_init(|| (copy, factor))
            }
        };
        Ok((copy.as_ref().unwrap_or(&self.inner), *factor))
    }

    /// The Levi-Civita connection of the mesh at a safe scale (rotations and
    /// frames do not depend on the scale).
    fn connection(&self) -> Result<&Connection, JsError> {
        if let Some(c) = self.connection.get() {
            return Ok(c);
        }
        let (mesh, _) = self.safe()?;
        let frames = match borrow(&self.frames)?.take() {
            Some(frames) => frames,
            None => TangentFrames::new(mesh).map_err(js_error)?,
        };
        let c = Connection::from_frames(mesh, frames).map_err(js_error)?;
        Ok(self.connection.get_or_init(|| c))
    }

    /// Calls `f` with the frames of the mesh at a safe scale: the
    /// connection's when it is built, else the frames alone (built on first
    /// use and kept for it).
    fn with_frames<R>(&self, f: impl FnOnce(&TangentFrames) -> R) -> Result<R, JsError> {
        if let Some(c) = self.connection.get() {
            return Ok(f(c));
        }
        let (mesh, _) = self.safe()?;
        let mut slot = borrow(&self.frames)?;
        let frames = match &mut *slot {
            Some(frames) => frames,
            empty => empty.insert(TangentFrames::new(mesh).map_err(js_error)?),
        };
        Ok(f(frames))
    }
}

/// A value computed on the mesh divided by `factor` (a power of two), in
/// the mesh's own units: multiplied by factor^`power` (areas 2, lengths 1,
/// gradients and curvatures −1, Gaussian curvatures −2), one exact step at a
/// time so that no intermediate power overflows.
fn scale_back(x: f64, factor: f64, power: i32) -> f64 {
    (0..power.unsigned_abs()).fold(x, |x, _| if power > 0 { x * factor } else { x / factor })
}

/// [`scale_back`] on every value.
fn scaled_back(mut values: Vec<f64>, factor: f64, power: i32) -> Vec<f64> {
    if factor != 1.0 {
        values.iter_mut().for_each(|x| *x = scale_back(*x, factor, power));
    }
    values
}

/// Points computed on the mesh divided by `factor`, in the mesh's own
/// units, flattened to x, y, z in single precision (for line drawing).
fn float32_points<'a>(points: impl IntoIterator<Item = &'a Vector3<f64>>, factor: f64) -> Vec<f32> {
    points.into_iter().flat_map(|p| [p.x, p.y, p.z]).map(|x| scale_back(x, factor, 1) as f32).collect()
}

#[wasm_bindgen]
impl Mesh {
    /// Parses OBJ text; polygons are kept as they are. Throws with the line
    /// number and the problem on malformed input.
    #[wasm_bindgen(js_name = fromObj)]
    pub fn from_obj(text: &str) -> Result<Mesh, JsError> {
        crate::read_obj(text).map(Mesh::wrap).map_err(js_error)
    }

    /// Builds a mesh from flat arrays: positions (3V), face sizes (F) and the
    /// faces' vertex ids (Σ sizes, 0-based).
    #[wasm_bindgen(js_name = fromArrays)]
    pub fn from_arrays(positions: &[f64], face_sizes: &[u32], face_vertices: &[u32]) -> Result<Mesh, JsError> {
        PolyMesh::from_flat(positions, face_sizes, face_vertices).map(Mesh::wrap).map_err(js_error)
    }

    /// Number of vertices.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> usize {
        self.inner.vertex_count()
    }

    /// Number of faces.
    #[wasm_bindgen(getter, js_name = faceCount)]
    pub fn face_count(&self) -> usize {
        self.inner.face_count()
    }

    /// Number of edges.
    #[wasm_bindgen(getter, js_name = edgeCount)]
    pub fn edge_count(&self) -> usize {
        self.inner.edge_count()
    }

    /// Vertex positions, Float64Array of length 3V (a copy).
    pub fn positions(&self) -> Vec<f64> {
        self.inner.positions().iter().flat_map(|p| [p.x, p.y, p.z]).collect()
    }

    /// Face sizes n_f, Uint32Array of length F.
    #[wasm_bindgen(js_name = faceSizes)]
    pub fn face_sizes(&self) -> Vec<u32> {
        self.inner.face_offsets().windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// The faces' vertex ids, concatenated (Uint32Array of length Σ n_f).
    #[wasm_bindgen(js_name = faceVertices)]
    pub fn face_vertices(&self) -> Vec<u32> {
        self.inner.face_vertices().to_vec()
    }

    /// Edges as vertex pairs (low, high), Uint32Array of length 2E.
    pub fn edges(&self) -> Vec<u32> {
        self.inner.topology().edges().iter().flatten().copied().collect()
    }

    /// The boundary: edges with one face, traced head to tail into loops,
    /// an array of Uint32Arrays of vertex ids, each following the faces'
    /// orientation. Empty on a closed mesh. A vertex where the boundary
    /// meets itself (non-manifold) appears once per pass through it, so two
    /// loops touching there are traced as one; where neighbouring faces
    /// disagree on orientation, a traced chain ends without closing, listing
    /// both its ends.
    #[wasm_bindgen(js_name = boundaryLoops)]
    pub fn boundary_loops(&self) -> js_sys::Array {
        self.inner.topology().boundary_loops().iter().map(|cycle| JsValue::from(Uint32Array::from(&cycle[..]))).collect()
    }

    /// Vertex areas a_v = Σ_{f∋v} a_f / n_f, Float64Array of length V.
    #[wasm_bindgen(js_name = vertexAreas)]
    pub fn vertex_areas(&self) -> Result<Vec<f64>, JsError> {
        let (mesh, factor) = self.safe()?;
        Ok(scaled_back(dec::vertex_areas(mesh), factor, 2))
    }

    /// Face areas a_f = |a_f| (Eq. 6), Float64Array of length F.
    #[wasm_bindgen(js_name = faceAreas)]
    pub fn face_areas(&self) -> Result<Vec<f64>, JsError> {
        let (mesh, factor) = self.safe()?;
        Ok(scaled_back(dec::face_areas(mesh), factor, 2))
    }

    /// Vertex normals (normalized sums of vector areas), Float64Array of length 3V.
    #[wasm_bindgen(js_name = vertexNormals)]
    pub fn vertex_normals(&self) -> Result<Vec<f64>, JsError> {
        Ok(dec::vertex_normals(self.safe()?.0).iter().flat_map(|n| [n.x, n.y, n.z]).collect())
    }

    /// The Laplacian Σ_f D_fᵗ M_f D_f (Eq. 14) as a V×V CSR object; λ defaults to 1.
    pub fn laplacian(&self, lambda: Option<f64>) -> Result<JsValue, JsError> {
        // L does not depend on the scale (a_f G_fᵗ G_f and P_f are dimensionless).
        dec::laplacian(self.safe()?.0, lambda.unwrap_or(DEFAULT_LAMBDA)).map(|l| csr_to_js(&l)).map_err(js_error)
    }

    /// The stacked face gradient G_f (Eq. 7) as a 3F×V CSR object.
    pub fn gradient(&self) -> Result<JsValue, JsError> {
        let (mesh, factor) = self.safe()?;
        let mut g = dec::gradient(mesh);
        g.data_mut().iter_mut().for_each(|x| *x = scale_back(*x, factor, -1));
        Ok(csr_to_js(&g))
    }

    /// Vertex mean curvature H_v = n_v·(L X)_v / (2 a_v), Float64Array of length V.
    #[wasm_bindgen(js_name = meanCurvature)]
    pub fn mean_curvature(&self, lambda: Option<f64>) -> Result<Vec<f64>, JsError> {
        let (mesh, factor) = self.safe()?;
        curvature::mean_curvature(mesh, lambda.unwrap_or(DEFAULT_LAMBDA)).map(|h| scaled_back(h, factor, -1)).map_err(js_error)
    }

    /// Face curvatures from the shape operator S_f (Eq. 23):
    /// `{ mean, gaussian }`, Float64Arrays of length F (trace/2 and determinant).
    #[wasm_bindgen(js_name = faceCurvatures)]
    pub fn face_curvatures(&self) -> Result<JsValue, JsError> {
        let (mesh, factor) = self.safe()?;
        let k = self.with_frames(|frames| shape::face_curvatures(mesh, frames))?;
        let object = Object::new();
        let column =
            |f: fn(&shape::Curvatures) -> f64, power| Float64Array::from(&scaled_back(k.iter().map(f).collect(), factor, power)[..]);
        set(&object, "mean", &column(|k| k.mean, -1).into());
        set(&object, "gaussian", &column(|k| k.gaussian, -2).into());
        Ok(object.into())
    }

    /// Vertex curvatures from the adjoint shape operator (Eq. 26): `{ mean,
    /// gaussian, k1, k2 }` (length V) and principal directions `d1, d2` (3V).
    #[wasm_bindgen(js_name = principalCurvatures)]
    pub fn principal_curvatures(&self) -> Result<JsValue, JsError> {
        let connection = self.connection()?;
        let (mesh, factor) = self.safe()?;
        let k = shape::vertex_curvatures(mesh, connection).map_err(js_error)?;
        let object = Object::new();
        let column = |f: &dyn Fn(&shape::Curvatures) -> f64, power| {
            JsValue::from(Float64Array::from(&scaled_back(k.iter().map(f).collect(), factor, power)[..]))
        };
        set(&object, "mean", &column(&|k| k.mean, -1));
        set(&object, "gaussian", &column(&|k| k.gaussian, -2));
        set(&object, "k1", &column(&|k| k.principal[0], -1));
        set(&object, "k2", &column(&|k| k.principal[1], -1));
        for (key, i) in [("d1", 0), ("d2", 1)] {
            let d: Vec<f64> = k.iter().flat_map(|k| [k.directions[i].x, k.directions[i].y, k.directions[i].z]).collect();
            set(&object, key, &Float64Array::from(&d[..]).into());
        }
        Ok(object.into())
    }

    /// Covariant derivative (Eq. 17) of a tangent vector per vertex (3V, world
    /// coordinates; normal parts are dropped): per face the world-space 3×3 tensor
    /// T_f (G_f^∇ u_f) T_fᵗ, row-major, row = derivative direction (9F).
    #[wasm_bindgen(js_name = covariantDerivative)]
    pub fn covariant_derivative(&self, u: &[f64]) -> Result<Vec<f64>, JsError> {
        if u.len() != 3 * self.inner.vertex_count() {
            return Err(JsError::new(&format!("expected 3 values per vertex ({}), got {}", 3 * self.inner.vertex_count(), u.len())));
        }
        let connection = self.connection()?;
        let (mesh, factor) = self.safe()?;
        let world: Vec<Vector3<f64>> = u.chunks_exact(3).map(|c| Vector3::new(c[0], c[1], c[2])).collect();
        let grad = vector::covariant_derivative(mesh, connection, &connection.to_vertex_coordinates(&world)).map_err(js_error)?;
        let tensors = grad
            .iter()
            .enumerate()
            .flat_map(|(f, g)| {
                let m = vector::face_tensor_to_world(connection, f, g);
                [m[(0, 0)], m[(0, 1)], m[(0, 2)], m[(1, 0)], m[(1, 1)], m[(1, 2)], m[(2, 0)], m[(2, 1)], m[(2, 2)]]
            })
            .collect();
        Ok(scaled_back(tensors, factor, -1))
    }

    /// The smoothest n-direction field (Knöppel et al. 2013 with the vector
    /// Laplacian of Eq. 20): options `{ degree = 1 (1, 2, 4, 6, …), constraints:
    /// [{ vertex, direction: [x, y, z] }], lambda = 1, alignmentWeight,
    /// tolerance = 1e-9, solver = "auto" }`. Returns one unit tangent
    /// representative vector per vertex (3V). The mesh keeps the solver of
    /// the last degree and λ, so calling again with other constraints (an
    /// editor) reuses its multigrid hierarchy, warm-started from the previous
    /// field, or from the second constrained call on its factor of L^∇
    /// ([`DirectionFieldOptions::solver`]).
    #[wasm_bindgen(js_name = smoothestDirectionField)]
    pub fn smoothest_direction_field(&self, options: JsValue) -> Result<Vec<f64>, JsError> {
        let options = DirectionFieldInput::parse(options)?;
        let mut cache = borrow(&self.field_solver)?;
        let reusable = cache.as_ref().is_some_and(|s| s.degree() == options.degree && s.lambda() == options.lambda);
        if !reusable {
            *cache = None;
            *cache = Some(DirectionFieldSolver::new(&self.inner, options.degree, options.lambda).map_err(js_error)?);
        }
        let solver = cache.as_mut().ok_or_else(|| JsError::new("internal: no direction-field solver"))?;
        let field = solver.solve(&self.inner, &options).map_err(js_error)?;
        Ok(flatten(&field.directions))
    }

    /// Singular faces of an n-direction field given by one representative per
    /// vertex (3V): `{ faces: Uint32Array, indices: Float64Array }`, indices in
    /// turns (multiples of 1/n); they add up to the Euler characteristic.
    #[wasm_bindgen(js_name = directionFieldSingularities)]
    pub fn direction_field_singularities(&self, directions: &[f64], degree: u32) -> Result<JsValue, JsError> {
        if !(1..=12).contains(&degree) {
            return Err(JsError::new(&format!("degree must be between 1 and 12, got {degree}")));
        }
        let world = vectors_from(directions, self.inner.vertex_count(), "directions")?;
        let connection = self.connection()?;
        let power: Vec<nalgebra::Vector2<f64>> =
            connection.to_vertex_coordinates(&world).iter().map(|u| direction_field::power_of(u, degree)).collect();
        let found = direction_field::singularities(self.safe()?.0, connection, &power, degree).map_err(js_error)?;
        let object = Object::new();
        set(&object, "faces", &Uint32Array::from(&found.iter().map(|s| s.face as u32).collect::<Vec<_>>()[..]).into());
        set(&object, "indices", &Float64Array::from(&found.iter().map(|s| s.index).collect::<Vec<_>>()[..]).into());
        Ok(object.into())
    }

    /// Evenly spaced streamlines of the n-direction field given by one
    /// representative per vertex (3V), traced polygon by polygon (Figs. 5, 12):
    /// options `{ spacing (mesh units, required), maxSamples = 2e6 }`; returns
    /// `{ points: Float32Array (3 per point), offsets: Uint32Array }`, line k
    /// being points offsets[k] to offsets[k + 1] − 1. Lines stop at boundaries,
    /// near singularities and half a spacing from a parallel line.
    #[wasm_bindgen(js_name = fieldStreamlines)]
    pub fn field_streamlines(&self, directions: &[f64], degree: u32, options: JsValue) -> Result<JsValue, JsError> {
        let input: StreamlineInput = parse_options(options, "streamline options")?;
        let world = vectors_from(directions, self.inner.vertex_count(), "directions")?;
        let spacing = input.spacing.ok_or_else(|| JsError::new("streamline options need a spacing (mesh units)"))?;
        let (mesh, factor) = self.safe()?;
        let mut options = streamlines::StreamlineOptions::with_spacing(spacing / factor);
        if let Some(m) = input.max_samples {
            if !(m.is_finite() && m >= 1.0) {
                return Err(JsError::new(&format!("maxSamples must be a positive number, got {m}")));
            }
            options.max_samples = m as usize;
        }
        let lines = streamlines::streamlines(mesh, &world, degree, &options).map_err(js_error)?;
        let points = float32_points(&lines.points, factor);
        let object = Object::new();
        set(&object, "points", &js_sys::Float32Array::from(&points[..]).into());
        set(&object, "offsets", &Uint32Array::from(&lines.offsets[..]).into());
        Ok(object.into())
    }

    /// Isolines {u = k · spacing} of a per-vertex scalar (V), traced per
    /// polygon: a Float32Array of segment end points (6 per segment), at most
    /// `maxSegments` (default 2e6) segments. Faces with a non-finite value have none.
    pub fn isolines(&self, values: &[f64], spacing: f64, max_segments: Option<u32>) -> Result<js_sys::Float32Array, JsError> {
        let (mesh, factor) = self.safe()?;
        let segments = level_set::level_sets(mesh, values, spacing, max_segments.map_or(2_000_000, |m| m as usize)).map_err(js_error)?;
        Ok(js_sys::Float32Array::from(&float32_points(segments.iter().flatten(), factor)[..]))
    }

    /// Heat-method geodesic distance (Crane et al. 2013) from the source
    /// vertices; options `{ timeFactor = 0.5, adaptTime = true, lambda = 1/3 }`
    /// (the shortest heat time t = timeFactor · h², h the mean edge length;
    /// see [`GeodesicOptions`]). Distance 0 at the sources. The mesh keeps a
    /// [`geodesic::GeodesicSolver`] for its last options: components of up
    /// to 150,000 vertices are factored on the first query and a later query
    /// is a few triangular solves; larger ones factor the heat step and solve
    /// the Poisson step by multigrid CG (see [`geodesic::DIRECT_GEODESIC_HEAT_VERTICES`]).
    #[wasm_bindgen(js_name = geodesicDistance)]
    pub fn geodesic_distance(&self, sources: &[u32], options: JsValue) -> Result<Vec<f64>, JsError> {
        let input: GeodesicInput = parse_options(options, "geodesic options")?;
        let defaults = GeodesicOptions::default();
        let options = GeodesicOptions {
            time_factor: input.time_factor.unwrap_or(defaults.time_factor),
            adapt_time: input.adapt_time.unwrap_or(defaults.adapt_time),
            lambda: input.lambda.unwrap_or(defaults.lambda),
            ..defaults
        };
        let sources: Vec<usize> = sources.iter().map(|&s| s as usize).collect();
        let mut cache = borrow(&self.geodesic)?;
        if cache.as_ref().is_none_or(|s| s.options() != &options) {
            *cache = None;
            *cache = Some(geodesic::GeodesicSolver::new(&self.inner, &options).map_err(js_error)?);
        }
        let solver = cache.as_mut().ok_or_else(|| JsError::new("internal: no geodesic solver"))?;
        solver.distance(&self.inner, &sources).map_err(js_error)
    }

    /// Harmonic interpolation (L u = 0) of values given at some vertices.
    /// `solver`: "auto" (default; factors components up to 150,000
    /// vertices), "direct" or "amg". The mesh keeps the interpolator of the
    /// last λ and solver, so new values at the same vertices cost a solve.
    #[wasm_bindgen(js_name = interpolateScalars)]
    pub fn interpolate_scalars(
        &self,
        vertices: &[u32],
        values: &[f64],
        lambda: Option<f64>,
        solver: Option<String>,
    ) -> Result<Vec<f64>, JsError> {
        if vertices.len() != values.len() {
            return Err(JsError::new(&format!("{} vertices but {} values", vertices.len(), values.len())));
        }
        let (lambda, solver) = (lambda.unwrap_or(DEFAULT_LAMBDA), linear_solver(solver.as_deref())?);
        let given: Vec<(usize, f64)> = vertices.iter().zip(values).map(|(&v, &x)| (v as usize, x)).collect();
        let mut cache = borrow(&self.scalar_interpolator)?;
        if cache.as_ref().is_none_or(|i| i.lambda() != lambda || i.solver() != solver) {
            *cache = None;
            *cache = Some(interpolation::ScalarInterpolator::new(&self.inner, lambda, solver).map_err(js_error)?);
        }
        let interpolator = cache.as_mut().ok_or_else(|| JsError::new("internal: no interpolator"))?;
        interpolator.interpolate(&self.inner, &given).map_err(js_error)
    }

    /// Vector Poisson interpolation (L^∇ u = 0, Eq. 20) of tangent vectors given
    /// at some vertices (3 values each); returns 3V world vectors. `solver` and
    /// the kept interpolator as for `interpolateScalars`.
    #[wasm_bindgen(js_name = interpolateVectors)]
    pub fn interpolate_vectors(
        &self,
        vertices: &[u32],
        vectors: &[f64],
        lambda: Option<f64>,
        solver: Option<String>,
    ) -> Result<Vec<f64>, JsError> {
        let given = vectors_from(vectors, vertices.len(), "vectors")?;
        let (lambda, solver) = (lambda.unwrap_or(DEFAULT_LAMBDA), linear_solver(solver.as_deref())?);
        let pairs: Vec<(usize, Vector3<f64>)> = vertices.iter().map(|&v| v as usize).zip(given).collect();
        let mut cache = borrow(&self.vector_interpolator)?;
        if cache.as_ref().is_none_or(|i| i.lambda() != lambda || i.solver() != solver) {
            *cache = None;
            *cache = Some(interpolation::VectorInterpolator::new(&self.inner, lambda, solver).map_err(js_error)?);
        }
        let interpolator = cache.as_mut().ok_or_else(|| JsError::new("internal: no interpolator"))?;
        interpolator.interpolate(&self.inner, &pairs).map(|w| flatten(&w)).map_err(js_error)
    }

    /// Statistics and problems (non-manifold edges, isolated vertices, …) as a plain object.
    pub fn diagnostics(&self) -> JsValue {
        let d = self.inner.diagnostics();
        let object = Object::new();
        let issue = |i: &crate::mesh::ElementIssue| {
            let o = Object::new();
            set(&o, "count", &JsValue::from(i.count as u32));
            set(&o, "examples", &Uint32Array::from(&i.examples.iter().map(|&e| e as u32).collect::<Vec<_>>()[..]).into());
            JsValue::from(o)
        };
        set(&object, "vertexCount", &JsValue::from(d.vertex_count as u32));
        set(&object, "faceCount", &JsValue::from(d.face_count as u32));
        set(&object, "edgeCount", &JsValue::from(d.edge_count as u32));
        let degrees = js_sys::Array::new();
        for &(degree, count) in &d.face_degrees {
            degrees.push(&js_sys::Array::of2(&JsValue::from(degree as u32), &JsValue::from(count as u32)));
        }
        set(&object, "faceDegrees", &degrees);
        set(&object, "boundaryEdges", &JsValue::from(d.boundary_edges as u32));
        set(&object, "boundaryLoops", &JsValue::from(d.boundary_loops as u32));
        set(&object, "components", &JsValue::from(d.components as u32));
        set(&object, "eulerCharacteristic", &JsValue::from(d.euler_characteristic as f64));
        set(&object, "isDisk", &JsValue::from(d.is_disk()));
        set(&object, "isSphere", &JsValue::from(d.is_sphere()));
        set(&object, "nonManifoldEdges", &issue(&d.non_manifold_edges));
        set(&object, "inconsistentlyOrientedEdges", &issue(&d.inconsistently_oriented_edges));
        set(&object, "nonManifoldVertices", &issue(&d.non_manifold_vertices));
        set(&object, "isolatedVertices", &issue(&d.isolated_vertices));
        set(&object, "degenerateFaces", &issue(&d.degenerate_faces));
        set(&object, "nonPlanarFaces", &issue(&d.non_planar_faces));
        set(&object, "verticesWithoutNormal", &issue(&d.vertices_without_normal));
        set(&object, "verticesWithoutArea", &issue(&d.vertices_without_area));
        set(&object, "faceComponents", &JsValue::from(d.face_components as u32));
        set(&object, "maxNonPlanarity", &JsValue::from(d.max_non_planarity));
        set(&object, "isManifold", &JsValue::from(d.is_manifold()));
        set(&object, "problems", &d.problems().into_iter().map(JsValue::from).collect::<js_sys::Array>());
        object.into()
    }

    /// Deformation gradients G_f Y_f (Eq. 7 on the rest shape, §6.1) to a pose
    /// Y (3V): 9F, row-major per face, row r = ∂Y/∂x_r. With `{ complete:
    /// true }` each is completed with the normal map (J_f = G_f Y_f + n_f n_f(Y)ᵗ),
    /// the form `poissonEditing` expects.
    #[wasm_bindgen(js_name = deformationGradients)]
    pub fn deformation_gradients(&self, pose: &[f64], options: JsValue) -> Result<Vec<f64>, JsError> {
        let input: GradientInput = parse_options(options, "deformation gradient options")?;
        let (mesh, factor) = self.safe()?;
        // The pose divided as the rest shape is: the gradients are ratios of lengths.
        let pose: Vec<Vector3<f64>> = vectors_from(pose, self.inner.vertex_count(), "pose")?.iter().map(|y| y / factor).collect();
        let gradients = if input.complete { editing::full_jacobians(mesh, &pose) } else { editing::deformation_gradients(mesh, &pose) }
            .map_err(js_error)?;
        Ok(gradients.iter().flat_map(|m| (0..9).map(move |k| m[(k / 3, k % 3)])).collect())
    }

    /// Poisson editing (Eq. 21): the positions (3V) minimizing Σ_f a_f ‖G_f(Y −
    /// X J_f)‖² + λ ‖P_f D_f (Y − X J_f)‖² for per-face targets J_f (9F,
    /// row-major, e.g. blended `deformationGradients(pose, { complete: true })`).
    /// Options `{ fixedVertices, fixedPositions (3 per vertex), lambda = 1,
    /// stabilization: "rest" | "flatten", solver: "auto" | "direct" | "amg" }`;
    /// without fixed vertices the centroid is kept. The editor (the factor of
    /// L for the fixed vertices, or its multigrid hierarchy; per-face blocks)
    /// is kept for the next call with the same options: interactive edits
    /// re-solve only.
    #[wasm_bindgen(js_name = poissonEditing)]
    pub fn poisson_editing(&self, jacobians: &[f64], options: JsValue) -> Result<Vec<f64>, JsError> {
        let input: EditingInput = parse_options(options, "editing options")?;
        if jacobians.len() != 9 * self.inner.face_count() {
            return Err(JsError::new(&format!("expected 9 values per face ({}), got {}", 9 * self.inner.face_count(), jacobians.len())));
        }
        let targets: Vec<nalgebra::Matrix3<f64>> = jacobians.chunks_exact(9).map(nalgebra::Matrix3::from_row_slice).collect();
        if input.fixed_positions.len() != 3 * input.fixed_vertices.len() {
            return Err(JsError::new(&format!(
                "{} fixed vertices need {} fixed coordinates, got {}",
                input.fixed_vertices.len(),
                3 * input.fixed_vertices.len(),
                input.fixed_positions.len()
            )));
        }
        // Solved on the mesh at a safe scale, the fixed positions divided as it is.
        let (mesh, factor) = self.safe()?;
        let fixed: Vec<(usize, Vector3<f64>)> = input
            .fixed_vertices
            .iter()
            .zip(input.fixed_positions.chunks_exact(3))
            .map(|(&v, p)| (v as usize, Vector3::new(p[0], p[1], p[2]) / factor))
            .collect();
        let stabilization = match input.stabilization.as_deref() {
            None | Some("rest") => editing::Stabilization::RestPoints,
            Some("flatten") => editing::Stabilization::Flatten,
            Some(other) => return Err(JsError::new(&format!("stabilization must be \"rest\" or \"flatten\", got '{other}'"))),
        };
        let options = editing::EditingOptions {
            lambda: input.lambda.unwrap_or(DEFAULT_LAMBDA),
            stabilization,
            solver: linear_solver(input.solver.as_deref())?,
            ..Default::default()
        };
        let mut cached = borrow(&self.editor)?;
        if cached.as_ref().is_none_or(|e| e.options() != &options) {
            *cached = None;
            *cached = Some(editing::PoissonEditor::new(mesh, &options).map_err(js_error)?);
        }
        let editor = cached.as_mut().expect("just built");
        editor.solve(mesh, &targets, &fixed).map(|y| scaled_back(flatten(&y), factor, 1)).map_err(js_error)
    }

    /// Suggestive contours and silhouettes seen from `camera` ([x, y, z]), §7.2:
    /// `{ suggestive, silhouette }`, Float32Arrays of segment end points (6 per
    /// segment), traced per polygon. Suggestive contours are the zeros of the
    /// radial curvature (adjoint shape operator, Eq. 26) where its derivative
    /// along the view exceeds `threshold` (default 0). The camera-independent
    /// part is computed on the first call and kept.
    pub fn contours(&self, camera: &[f64], threshold: Option<f64>) -> Result<JsValue, JsError> {
        if camera.len() != 3 {
            return Err(JsError::new(&format!("the camera position needs 3 coordinates, got {}", camera.len())));
        }
        let (mesh, factor) = self.safe()?;
        let extractor = match self.contours.get() {
            Some(e) => e,
            None => {
                let e = contours::ContourExtractor::new(mesh).map_err(js_error)?;
                self.contours.get_or_init(|| e)
            }
        };
        // The camera divided as the mesh is; the threshold bounds a derivative of a curvature (1/length²).
        let camera = Vector3::new(camera[0], camera[1], camera[2]) / factor;
        let threshold = scale_back(threshold.unwrap_or(0.0), factor, 2);
        let found = extractor.extract(mesh, &camera, threshold).map_err(js_error)?;
        let pack = |segments: &[contours::Segment]| -> JsValue {
            js_sys::Float32Array::from(&float32_points(segments.iter().flatten(), factor)[..]).into()
        };
        let object = Object::new();
        set(&object, "suggestive", &pack(&found.suggestive));
        set(&object, "silhouette", &pack(&found.silhouette));
        Ok(object.into())
    }

    /// Tutte embedding of a disk-like mesh onto the unit disk (uniform
    /// weights on the polygon edges): Float64Array 2V. Throws for other
    /// topologies, naming the boundary loops and the genus.
    #[wasm_bindgen(js_name = tutteEmbedding)]
    pub fn tutte_embedding(&self) -> Result<Vec<f64>, JsError> {
        parameterization::tutte(&self.inner).map(|uv| uv.iter().flat_map(|u| [u.x, u.y]).collect()).map_err(js_error)
    }

    /// ARAP parameterization (Eq. 22 with Ψ(F) = ‖F − R‖², Liu et al. 2008),
    /// local/global from the Tutte embedding on the mesh rescaled to unit area:
    /// options `{ lambda = 1, gradientTolerance = 1e-4, maxIterations = 200,
    /// solver = "auto" }` (`"direct"`, `"amg"`: see [`LinearSolver`](crate::solve::LinearSolver));
    /// returns `{ uv (2V, mesh units), iterations, energies, gradientNorm,
    /// linearIterations }`.
    #[wasm_bindgen(js_name = arapParameterization)]
    pub fn arap_parameterization(&self, options: JsValue) -> Result<JsValue, JsError> {
        let input: ArapInput = parse_options(options, "ARAP options")?;
        let defaults = parameterization::ArapOptions::default();
        let options = parameterization::ArapOptions {
            lambda: input.lambda.unwrap_or(defaults.lambda),
            gradient_tolerance: input.gradient_tolerance.unwrap_or(defaults.gradient_tolerance),
            max_iterations: input.max_iterations.map(|m| m as usize).unwrap_or(defaults.max_iterations),
            solver: linear_solver(input.solver.as_deref())?,
        };
        parameterization::arap(&self.inner, &options).map(|r| parameterization_object(&r)).map_err(js_error)
    }

    /// Spectral conformal parameterization (Mullen et al. 2008) with the
    /// polygon Laplacian: options `{ lambda = 0.01, area = "deformation-gradient"
    /// | "polygon-areas", tolerance = 1e-8, maxIterations = 200, solver =
    /// "auto" | "direct" | "amg" }`; returns
    /// `{ uv (2V, scaled to the mesh's area), eigenvalue, iterations,
    /// linearIterations }`. Throws for non-disks.
    #[wasm_bindgen(js_name = spectralConformal)]
    pub fn spectral_conformal(&self, options: JsValue) -> Result<JsValue, JsError> {
        let input: SpectralInput = parse_options(options, "spectral conformal options")?;
        let defaults = parameterization::SpectralOptions::default();
        let area = match input.area.as_deref() {
            None | Some("deformation-gradient") => parameterization::AreaTerm::DeformationGradient,
            Some("polygon-areas") => parameterization::AreaTerm::PolygonAreas,
            Some(other) => {
                return Err(JsError::new(&format!("unknown area term \"{other}\" (use \"deformation-gradient\" or \"polygon-areas\")")))
            }
        };
        let options = parameterization::SpectralOptions {
            lambda: input.lambda.unwrap_or(defaults.lambda),
            area,
            tolerance: input.tolerance.unwrap_or(defaults.tolerance),
            max_iterations: input.max_iterations.map(|m| m as usize).unwrap_or(defaults.max_iterations),
            solver: linear_solver(input.solver.as_deref())?,
        };
        let result = parameterization::spectral_conformal(&self.inner, &options).map_err(js_error)?;
        let object = Object::new();
        set(&object, "uv", &uv_array(&result.uv).into());
        set(&object, "eigenvalue", &JsValue::from(result.eigenvalue));
        set(&object, "iterations", &JsValue::from(result.iterations as u32));
        set(&object, "linearIterations", &JsValue::from(result.linear_iterations as u32));
        Ok(object.into())
    }

    /// Projected Newton on Eq. 22 with an isotropic energy and the
    /// flip-avoiding line search: options `{ energy = "symmetric-dirichlet" |
    /// "arap" | "conformal", lambda = 1, gradientTolerance = 1e-4,
    /// maxIterations = 100, initial (2V, default the Tutte embedding),
    /// solver = "auto" | "direct" | "amg" }`;
    /// returns `{ uv (2V), iterations, energies, gradientNorm, linearIterations }`.
    #[wasm_bindgen(js_name = minimizeDistortion)]
    pub fn minimize_distortion(&self, options: JsValue) -> Result<JsValue, JsError> {
        let input: NewtonInput = parse_options(options, "distortion options")?;
        let defaults = parameterization::NewtonOptions::default();
        let energy = match input.energy.as_deref() {
            None | Some("symmetric-dirichlet") => parameterization::DistortionEnergy::SymmetricDirichlet,
            Some("arap") => parameterization::DistortionEnergy::Arap,
            Some("conformal") => parameterization::DistortionEnergy::Conformal,
            Some(other) => {
                return Err(JsError::new(&format!("unknown energy \"{other}\" (use \"symmetric-dirichlet\", \"arap\" or \"conformal\")")))
            }
        };
        let n = self.inner.vertex_count();
        let initial = match input.initial {
            Some(values) if values.len() != 2 * n => {
                return Err(JsError::new(&format!("initial: expected 2 values per vertex ({}), got {}", 2 * n, values.len())))
            }
            Some(values) => Some(values.chunks_exact(2).map(|c| nalgebra::Vector2::new(c[0], c[1])).collect()),
            None => None,
        };
        let options = parameterization::NewtonOptions {
            energy,
            lambda: input.lambda.unwrap_or(defaults.lambda),
            gradient_tolerance: input.gradient_tolerance.unwrap_or(defaults.gradient_tolerance),
            max_iterations: input.max_iterations.map(|m| m as usize).unwrap_or(defaults.max_iterations),
            initial,
            solver: linear_solver(input.solver.as_deref())?,
        };
        parameterization::minimize_distortion(&self.inner, &options).map(|r| parameterization_object(&r)).map_err(js_error)
    }

    /// This mesh with a hole of `faces` faces around face `seed` (breadth
    /// first): `{ mesh, vertices, faces }`, `vertices[i]` and `faces[f]` the
    /// indices here of the new mesh's vertex i and face f. Opens a closed
    /// genus-0 mesh into a disk.
    #[wasm_bindgen(js_name = cutHole)]
    pub fn cut_hole(&self, seed: u32, faces: u32) -> Result<JsValue, JsError> {
        if seed as usize >= self.inner.face_count() {
            return Err(JsError::new(&format!("seed face {seed} out of range (the mesh has {} faces)", self.inner.face_count())));
        }
        if faces as usize >= self.inner.face_count() {
            return Err(JsError::new(&format!("cannot remove {faces} of {} faces", self.inner.face_count())));
        }
        let (cut, vertices, kept_faces) = crate::generate::cut_hole(&self.inner, seed as usize, faces as usize);
        let object = Object::new();
        set(&object, "mesh", &Mesh::wrap(cut).into());
        set(&object, "vertices", &Uint32Array::from(&vertices[..]).into());
        set(&object, "faces", &Uint32Array::from(&kept_faces[..]).into());
        Ok(object.into())
    }

    /// A repaired copy (see `CleanOptions`): options `{ mergeVertices = 0
    /// (a distance, or false), removeDegenerate = true, removeIsolated =
    /// true, orient = true }`. Returns `{ mesh, vertexMap (per input vertex
    /// its new index, 0xFFFFFFFF if removed), faceMap (per new face its input
    /// face), mergedVertices, removedFaces, removedVertices, flippedFaces }`.
    pub fn cleaned(&self, options: JsValue) -> Result<JsValue, JsError> {
        let input: CleanInput = parse_options(options, "clean options")?;
        let merge = match input.merge_vertices {
            None => Some(0.0),
            Some(MergeInput::Enabled(false)) => None,
            Some(MergeInput::Enabled(true)) => Some(0.0),
            Some(MergeInput::Tolerance(t)) => Some(t),
        };
        let options = crate::mesh::CleanOptions {
            merge_vertices: merge,
            remove_degenerate: input.remove_degenerate.unwrap_or(true),
            remove_isolated: input.remove_isolated.unwrap_or(true),
            orient: input.orient.unwrap_or(true),
        };
        let c = self.inner.cleaned(&options).map_err(js_error)?;
        let object = Object::new();
        set(&object, "mesh", &Mesh::wrap(c.mesh).into());
        set(&object, "vertexMap", &Uint32Array::from(&c.vertex_map[..]).into());
        set(&object, "faceMap", &Uint32Array::from(&c.face_map[..]).into());
        set(&object, "mergedVertices", &JsValue::from(c.merged_vertices as u32));
        set(&object, "removedFaces", &JsValue::from(c.removed_faces as u32));
        set(&object, "removedVertices", &JsValue::from(c.removed_vertices as u32));
        set(&object, "flippedFaces", &JsValue::from(c.flipped_faces as u32));
        Ok(object.into())
    }

    /// The face-connected components as meshes of their own: an array of `{
    /// mesh, vertices, faces }`, where `vertices[i]` and `faces[f]` are the
    /// indices here of the component's vertex i and face f. Vertices in no
    /// face are in no component.
    pub fn components(&self) -> js_sys::Array {
        let split = self.inner.components();
        split
            .parts()
            .iter()
            .map(|c| {
                let object = Object::new();
                set(&object, "mesh", &Mesh::wrap(c.mesh(&self.inner).clone()).into());
                set(&object, "vertices", &Uint32Array::from(&c.vertices[..]).into());
                set(&object, "faces", &Uint32Array::from(&c.faces[..]).into());
                JsValue::from(object)
            })
            .collect()
    }

    /// Per-face distortion of a parameterization (2V): `{ conformal, area }`,
    /// Float64Arrays of length F with σ₁/σ₂ and σ₁σ₂ of the 2D deformation gradient.
    #[wasm_bindgen(js_name = parameterizationDistortion)]
    pub fn parameterization_distortion(&self, uv: &[f64]) -> Result<JsValue, JsError> {
        if uv.len() != 2 * self.inner.vertex_count() {
            return Err(JsError::new(&format!("expected 2 values per vertex ({}), got {}", 2 * self.inner.vertex_count(), uv.len())));
        }
        let points: Vec<nalgebra::Vector2<f64>> = uv.chunks_exact(2).map(|c| nalgebra::Vector2::new(c[0], c[1])).collect();
        let d = parameterization::distortion(&self.inner, &points).map_err(js_error)?;
        let object = Object::new();
        set(&object, "conformal", &Float64Array::from(&d.iter().map(|d| d.conformal).collect::<Vec<_>>()[..]).into());
        set(&object, "area", &Float64Array::from(&d.iter().map(|d| d.area).collect::<Vec<_>>()[..]).into());
        Ok(object.into())
    }

    /// Triangles for display only (ear clipping of each polygon in its plane;
    /// no operator uses them): `{ indices: Uint32Array (3T), triangleFaces:
    /// Uint32Array (T) }`. Wireframes should draw `edges()`, the polygon edges.
    #[wasm_bindgen(js_name = displayTriangles)]
    pub fn display_triangles(&self) -> Result<JsValue, JsError> {
        let t = crate::mesh::display_triangles(self.safe()?.0);
        let object = Object::new();
        set(&object, "indices", &Uint32Array::from(&t.indices[..]).into());
        set(&object, "triangleFaces", &Uint32Array::from(&t.faces[..]).into());
        Ok(object.into())
    }

    /// Panics while holding one of the mesh's caches, so that tests can check
    /// that the mesh then refuses further calls clearly. Not part of the API.
    #[doc(hidden)]
    #[wasm_bindgen(js_name = __panicForTesting)]
    pub fn panic_for_testing(&self) -> Result<(), JsError> {
        let _held = borrow(&self.field_solver)?;
        panic!("deliberate test panic inside a mesh call");
    }

    /// The mesh as OBJ text.
    #[wasm_bindgen(js_name = toObj)]
    pub fn to_obj(&self) -> String {
        crate::write_obj(&self.inner)
    }
}

#[derive(Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct ConstraintInput {
    vertex: usize,
    direction: [f64; 3],
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct StreamlineInput {
    spacing: Option<f64>,
    max_samples: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct DirectionFieldInput {
    degree: Option<u32>,
    lambda: Option<f64>,
    constraints: Vec<ConstraintInput>,
    alignment_weight: Option<f64>,
    tolerance: Option<f64>,
    solver: Option<String>,
}

impl DirectionFieldInput {
    fn parse(options: JsValue) -> Result<DirectionFieldOptions, JsError> {
        if let Ok(constraints) = js_sys::Reflect::get(&options, &JsValue::from_str("constraints")) {
            super::convert::reject_unknown_element_keys::<ConstraintInput>(&constraints, "direction field constraint")?;
        }
        let input: DirectionFieldInput = parse_options(options, "direction field options")?;
        Ok(DirectionFieldOptions {
            degree: input.degree.unwrap_or(1),
            lambda: input.lambda.unwrap_or(DEFAULT_LAMBDA),
            constraints: input.constraints.iter().map(|c| (c.vertex, Vector3::from(c.direction))).collect(),
            alignment_weight: input.alignment_weight,
            tolerance: input.tolerance,
            solver: linear_solver(input.solver.as_deref())?,
        })
    }
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct CleanInput {
    merge_vertices: Option<MergeInput>,
    remove_degenerate: Option<bool>,
    remove_isolated: Option<bool>,
    orient: Option<bool>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum MergeInput {
    Enabled(bool),
    Tolerance(f64),
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct GeodesicInput {
    time_factor: Option<f64>,
    adapt_time: Option<bool>,
    lambda: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct GradientInput {
    complete: bool,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct EditingInput {
    fixed_vertices: Vec<u32>,
    fixed_positions: Vec<f64>,
    lambda: Option<f64>,
    stabilization: Option<String>,
    solver: Option<String>,
}

/// `{ uv, iterations, energies, gradientNorm, linearIterations }` of an iterative parameterization.
fn parameterization_object(result: &parameterization::Parameterization) -> JsValue {
    let object = Object::new();
    set(&object, "uv", &uv_array(&result.uv).into());
    set(&object, "iterations", &JsValue::from(result.iterations as u32));
    set(&object, "energies", &Float64Array::from(&result.energies[..]).into());
    set(&object, "gradientNorm", &JsValue::from(result.gradient_norm));
    set(&object, "linearIterations", &JsValue::from(result.linear_iterations as u32));
    set(&object, "skippedFaces", &JsValue::from(result.skipped_faces as u32));
    object.into()
}

/// Parameter coordinates as a Float64Array (2V).
fn uv_array(uv: &[nalgebra::Vector2<f64>]) -> Float64Array {
    let flat: Vec<f64> = uv.iter().flat_map(|u| [u.x, u.y]).collect();
    Float64Array::from(&flat[..])
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct SpectralInput {
    lambda: Option<f64>,
    area: Option<String>,
    tolerance: Option<f64>,
    max_iterations: Option<u32>,
    solver: Option<String>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct NewtonInput {
    energy: Option<String>,
    lambda: Option<f64>,
    gradient_tolerance: Option<f64>,
    max_iterations: Option<u32>,
    initial: Option<Vec<f64>>,
    solver: Option<String>,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default, deny_unknown_fields)]
struct ArapInput {
    lambda: Option<f64>,
    gradient_tolerance: Option<f64>,
    max_iterations: Option<u32>,
    solver: Option<String>,
}

/// The `solver` option: "auto" (default), "direct" or "amg".
fn linear_solver(name: Option<&str>) -> Result<crate::solve::LinearSolver, JsError> {
    match name {
        None => Ok(crate::solve::LinearSolver::Auto),
        Some(n) => crate::solve::LinearSolver::parse(n)
            .ok_or_else(|| JsError::new(&format!("unknown solver '{n}' (expected \"auto\", \"direct\" or \"amg\")"))),
    }
}
