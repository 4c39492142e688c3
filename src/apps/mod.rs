//! Applications of §7 built on the operators: curvature, Poisson problems,
//! interpolation, direction fields, geodesic distance, and shape editing
//! with the deformation gradient (§6.1), suggestive contours and
//! silhouettes, per-polygon level sets, and streamlines of direction fields.

pub mod contours;
pub mod curvature;
pub mod direction_field;
pub mod editing;
pub mod geodesic;
pub mod interpolation;
pub mod level_set;
pub mod parameterization;
pub mod poisson;
pub mod streamlines;
