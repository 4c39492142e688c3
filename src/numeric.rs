//! Scalar helpers shared by the kernels.

/// √(x² + y²) without spurious overflow or underflow, as `f64::hypot`, but
/// by a square root wherever x² + y² is a normal number: `hypot` is a libm
/// call in wasm builds, and the kernels that normalize a 2-vector per mesh
/// corner or per multigrid node spend a visible share of their time in it.
/// Within one machine epsilon relative of `hypot`; NaN in, NaN out.
#[inline]
pub(crate) fn length_2d(x: f64, y: f64) -> f64 {
    let squared = x * x + y * y;
    if squared.is_normal() {
        squared.sqrt()
    } else {
        x.hypot(y)
    }
}

#[cfg(test)]
mod tests {
    use super::length_2d;

    #[test]
    fn the_length_matches_hypot_across_the_double_range() {
        // Edge cases (hypot's branch), then spread pairs at three scales
        // (the square root's branch: measured at most 1.0 ε from hypot).
        let edges = [(3.0, 4.0), (1e-200, 1e-200), (1e200, -1e200), (0.0, 0.0), (-0.0, 5e-324), (1.0, 1e-170), (f64::MAX, 1.0)];
        let spread = (0..10_000).flat_map(|i| {
            let x = (i as f64 * 0.618_033_988_749_895).fract() - 0.5;
            let y = (i as f64 * 0.414_213_562_373_095).fract() * 3.0 - 1.0;
            [1.0, 1e-100, 1e100].map(|scale| (x * scale, y * scale))
        });
        for (x, y) in edges.into_iter().chain(spread) {
            let (ours, reference) = (length_2d(x, y), x.hypot(y));
            assert!((ours - reference).abs() <= 2.0 * f64::EPSILON * reference, "({x:e}, {y:e}): {ours:e} against {reference:e}");
        }
        assert!(length_2d(f64::NAN, 1.0).is_nan());
        assert_eq!(length_2d(f64::INFINITY, 1.0), f64::INFINITY);
    }
}
