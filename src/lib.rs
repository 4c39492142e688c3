//! # polyddg
//!
//! Discrete differential operators on polygonal meshes, after de Goes, Butts
//! and Desbrun, *Discrete Differential Operators on Polygonal Meshes*, ACM
//! TOG 39(4), 2020. Every operator works on arbitrary simple polygons, planar
//! or not, convex or not; nothing is ever triangulated.
//!
//! ```
//! use polyddg::{dec, read_obj};
//! // A unit square split into two quads.
//! let mesh = read_obj("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nf 1 2 5 4\nf 2 3 6 5\n").unwrap();
//! let l = dec::laplacian(&mesh, 1.0).unwrap(); // Σ_f D_fᵗ M_f D_f (Eq. 14)
//! let ones = vec![1.0; mesh.vertex_count()];
//! assert!(polyddg::sparse::mul_vec(&l, &ones).iter().all(|v| v.abs() < 1e-12));
//! ```
//!
//! ## Where each part of the paper lives
//!
//! | paper | what | where |
//! |---|---|---|
//! | §2, Table 1 | X_f, D_f, A_f, E_f, B_f, c_f, a_f, n_f | [`local::Face`], [`local::FaceFrame`] |
//! | Eq. 6 | polygonal vector area | [`local::FaceFrame::vector_area`], [`dec::face_vector_areas`] |
//! | Eqs. 7–9 | gradient G_f, g_f^v, linear precision | [`local::Face::gradient`], [`local::Face::gradient_vector`], [`dec::gradient`] |
//! | §4.1 | d0, d1 | [`dec::d0`], [`dec::d1`] |
//! | Eq. 10 | flat V_f | [`local::Face::flat`] |
//! | Eq. 11 | sharp U_f | [`local::Face::sharp`] |
//! | Eq. 12 | projection P_f | [`local::Face::projection`] |
//! | Eq. 13, §4.6 | 1-form inner product M_f (λ or Z_f) | [`local::Face::inner_product_1form`], [`local::Face::inner_product_1form_stabilized`], [`dec::star1`] |
//! | §4.4 | 0- and 2-form inner products, degenerate faces | [`dec::star0`], [`dec::star2`], [`local::DEGENERATE_AREA_RATIO`] |
//! | §4.5, Eqs. 14–15 | divergence, curl, Laplacian, Dirichlet energy | [`dec::divergence`], [`dec::curl`], [`dec::laplacian`], [`local::Face::dirichlet_energy`] |
//! | §5.1, Eq. 16 | frames T_v, T_f, Q_f^v, connection R_f^v (and Rⁿ) | [`vector::Connection`], [`vector::minimal_rotation`], [`vector::rotation_power`] |
//! | §5.2, Eqs. 17–19 | covariant derivative, divergence, curl, Killing, directional derivative, covariant projection | [`vector::covariant_derivative`], [`vector::covariant_projection`] |
//! | §5.3, Eq. 20 | vector Laplacian (n-direction fields) | [`vector::vector_laplacian`] |
//! | §6.2, Eq. 23 | shape operator, face curvatures | [`shape::shape_operator`], [`shape::face_curvatures`] |
//! | §6.3, Eqs. 24–26 | adjoint gradient, covariant derivative, shape operator | [`shape::adjoint_gradient`], [`shape::adjoint_covariant_derivative`], [`shape::adjoint_shape_operator`] |
//! | §5.4, Fig. 5 | smoothest n-direction fields, constraints, singularities | [`apps::direction_field::smoothest_direction_field`], [`apps::direction_field::DirectionFieldSolver`], [`apps::direction_field::singularities`] |
//! | §6.1 | deformation gradients G_f Y_f | [`apps::editing::deformation_gradients`] |
//! | §7.1, Figs. 2–4, 8, 10 | the paper's numerical experiments | [`experiments`] |
//! | §7.1, Fig. 2 | vertex mean curvature | [`apps::curvature::mean_curvature`] |
//! | §7.1, Fig. 4 | Poisson problems | [`apps::poisson::solve_poisson`] |
//! | §7.2, Fig. 1 | scalar and vector interpolation | [`apps::interpolation::interpolate_scalars`], [`apps::interpolation::interpolate_vectors`]; prepared: [`apps::interpolation::ScalarInterpolator`], [`apps::interpolation::VectorInterpolator`] |
//! | §7.2, Eq. 21, Figs. 6 and 9 | Poisson editing | [`apps::editing::poisson_editing`], [`apps::editing::PoissonEditor`] |
//! | §7.2, Eq. 22, Figs. 7 and 10 | Tutte, ARAP, spectral conformal and projected Newton parameterizations | [`apps::parameterization::tutte`], [`apps::parameterization::arap`], [`apps::parameterization::spectral_conformal`], [`apps::parameterization::minimize_distortion`] |
//! | §7.2 | heat geodesics, suggestive contours (Fig. 11) | [`apps::geodesic::geodesic_distance`], [`apps::contours::contours`] |
//! | §7.2 (Chen et al. 2008 in the paper) | linear and eigen solves | [`solve`]: our PCG with smoothed-aggregation multigrid, IC(0) and Jacobi; LOBPCG; prepared solvers |
//!
//! ## Conventions
//!
//! Faces are counter-clockwise seen from outside; global edges run from the
//! lower to the higher vertex id; λ defaults to 1; the Laplacian is positive
//! semi-definite; the vertex area is a_v = Σ_{f∋v} a_f / n_f.
//!
//! ## Messy meshes
//!
//! Every mesh that loads works with every operation; one bad element never
//! refuses the whole mesh. Per-vertex and per-face outputs are `NaN` exactly
//! where a value is undefined, as each function documents:
//!
//! - **Zero-area faces** stay in the operators with G_f = 0 and P_f = I
//!   (§4.4, [`local::DEGENERATE_AREA_RATIO`]); per-face derivatives (face
//!   curvatures, the covariant derivative) are `NaN` there, and
//!   parameterization energies and distortion means skip them.
//! - **Vertices whose faces all have zero area** get `NaN` mean and principal
//!   curvatures and a normal from the least-squares plane of their neighbours
//!   ([`dec::NormalSource::NeighbourPlane`]).
//! - **Vertices whose vector areas cancel** take their largest face's normal
//!   ([`dec::NormalSource::LargestFace`]); every value is defined there.
//! - **Vertices in no face** are `NaN` in every per-vertex output and left out
//!   of every solve.
//! - **Several components** ([`mesh::Components`]) are solved each by itself;
//!   a component without boundary values or constraints gets its constant (or
//!   its own smoothest field) fixed as a closed mesh does, and distances are
//!   `Infinity` on components without a source.
//! - **Coordinates of extreme scale**: the smoothest field, the geodesic
//!   distance, interpolation, the parameterizations and their distortion
//!   measures solve a mesh whose
//!   largest coordinate is outside [`mesh::SAFE_COORDINATES`] (1e-60 to
//!   1e60) on a copy at unit scale ([`PolyMesh::at_safe_scale`]) and scale
//!   their results back, so they hold from 1e-300 to 1e300, as do
//!   [`PolyMesh::diagnostics`] and [`PolyMesh::cleaned`]. The Rust
//!   operators, curvatures, Poisson editing and contours are computed at the
//!   mesh's own scale: they hold from 1e-75 to 1e75 (within 4e-14 of the
//!   unit-scale values on Spot); beyond 1e±77 squares of lengths and areas
//!   leave double range, and their values are wrong: infinite above,
//!   inaccurate below (a relative 1e-4 at 1e-78, gradients lost at 1e-80).
//!   Compute them there on [`PolyMesh::at_safe_scale`] and scale them back,
//!   as the JavaScript API does for every call.
//! - **Non-manifold and inconsistently oriented elements** are accepted: the
//!   operators are sums over faces.
//!
//! [`mesh::Diagnostics`] counts each defect with examples, and
//! [`PolyMesh::cleaned`] repairs a mesh explicitly (merging, removing and
//! orienting, with index maps).

#![warn(missing_docs)]
// `!(x > y)` is used on purpose: it is true for NaN, which must fail the test.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod apps;
mod assembly;
pub mod dec;
pub mod error;
pub mod experiments;
pub mod generate;
pub mod local;
pub mod mesh;
mod numeric;
pub mod shape;
pub mod solve;
pub mod sparse;
pub mod vector;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::{Error, MeshError, ObjError, ObjErrorKind, Result, SolveError};
pub use mesh::{read_obj, write_obj, Diagnostics, PolyMesh, Topology};
pub use sparse::Csr;

/// The stabilization weight λ of Eq. 13 recommended by the paper (§7.1).
pub const DEFAULT_LAMBDA: f64 = 1.0;
