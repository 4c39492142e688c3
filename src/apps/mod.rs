//! Applications of §7 built on the operators: curvature, Poisson problems,
//! interpolation, direction fields and geodesic distance.

pub mod curvature;
pub mod direction_field;
pub mod geodesic;
pub mod interpolation;
pub mod poisson;
