//! Applications of §7 built on the operators: curvature and Poisson problems.

pub mod curvature;
pub mod poisson;
