//! The smallest eigenpair of a complex Hermitian problem A x = σ M x (A
//! positive semi-definite, M diagonal positive), by LOBPCG with a block of
//! one complex vector.
//!
//! The real form of a Hermitian matrix pairs every eigenvalue (x and i·x),
//! so the real block solver ([`super::smallest_eigenpairs_with`]) needs a
//! block of two to span one eigenvector and multiplies six vectors per
//! step. Here the trial space [x, w, p] is spanned over ℂ: one complex
//! product A w and one preconditioner application per step. The products
//! A x and A p are carried along as the same combinations of the trial
//! basis' products (Knyazev 2001).
//!
//! Each step's Rayleigh–Ritz problem is formed from the Gram matrix
//! [x w p]ᴴ M [x w p] and the projection [x w p]ᴴ A [x w p], in one pass over
//! the vectors, and solved by a Cholesky factorization of the (diagonally
//! scaled) Gram matrix; a second pass updates x, p, their products and the
//! residual. Explicit M-orthonormalization would read the vectors a dozen
//! times, about as long as the multigrid cycle takes. When the trial vectors
//! are too close to dependent for the factorization to keep its digits (a
//! pivot below [`MIN_GRAM_PIVOT`]), that step M-orthonormalizes them instead
//! (Gram–Schmidt, repeated after cancellation; dependent directions are
//! dropped, as Hetmaniuk & Lehoucq 2006 do) with their products transformed
//! alike.
//!
//! Vectors are interleaved (re, im) `f64` slices, as the preconditioners and
//! [`crate::sparse::as_complex`] take them.

use super::eigen::EnergyTest;
use super::{EigenOptions, Preconditioner};
use crate::error::SolveError;
use crate::sparse::{as_complex, as_complex_mut, hermitian_spmv, Complex, ComplexCsr};
use nalgebra::{DMatrix, SymmetricEigen};

/// What [`smallest_hermitian_eigenpair`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct HermitianEigenpair {
    /// σ₁, the smallest eigenvalue.
    pub value: f64,
    /// x₁ (interleaved re, im) with xᴴ M x = 1.
    pub vector: Vec<f64>,
    /// LOBPCG iterations done.
    pub iterations: usize,
}

/// xᴴ diag(m) y over interleaved vectors (`m` one weight per complex entry).
fn m_dot(m: &[f64], x: &[f64], y: &[f64]) -> Complex {
    let mut sum = Complex::new(0.0, 0.0);
    for ((m, x), y) in m.iter().zip(as_complex(x)).zip(as_complex(y)) {
        sum += x.conj() * y * *m;
    }
    sum
}

/// y += c x.
fn axpy(c: Complex, x: &[f64], y: &mut [f64]) {
    as_complex_mut(y).iter_mut().zip(as_complex(x)).for_each(|(y, x)| *y += c * x);
}

/// Coarse modes asked of the preconditioner for the start vector. Measured
/// (LOBPCG iterations of the smoothest 4-field against a generic start;
/// both end within 1e-6 of the minimum energy, the generic start's knot
/// furthest at 8.5e-7): the 100k cube sphere 75 → 64, the 1.5k one 60 → 57,
/// the icosphere of 10k vertices 25 → 12, wingnut 31 → 19, Spot 20 → 18, the
/// knot 24 → 21, the scan-like mesh 58 → 57, the 131k torus 26 → 20, the
/// mountain 26 both. One mode does about as well (the cube spheres 62 and
/// 51, wingnut 20, Spot 17) except on the knot (24).
const START_MODES: usize = 4;

/// A trial vector and its product with A.
struct Trial {
    v: Vec<f64>,
    av: Vec<f64>,
}

/// M-orthonormalizes `candidates` in order (Gram–Schmidt, repeated once
/// after cancellation), applying every operation to their products too;
/// drops vectors that keep at most 10⁻¹⁰ of their norm.
fn orthonormalize(m: &[f64], candidates: Vec<Trial>) -> Vec<Trial> {
    let mut basis: Vec<Trial> = Vec::with_capacity(candidates.len());
    for mut t in candidates {
        let before = m_dot(m, &t.v, &t.v).re.sqrt();
        if !(before > 0.0 && before.is_finite()) {
            continue;
        }
        // A second pass only after cancellation: when one pass kept at least
        // 1/√2 of the norm, the result is orthogonal to working precision
        // ("twice is enough", Parlett 1980, §6.9, Kahan's criterion).
        let mut after = before;
        for _ in 0..2 {
            if basis.is_empty() {
                break;
            }
            let previous = after;
            for q in &basis {
                let c = -m_dot(m, &q.v, &t.v);
                axpy(c, &q.v, &mut t.v);
                axpy(c, &q.av, &mut t.av);
            }
            after = m_dot(m, &t.v, &t.v).re.sqrt();
            if after >= std::f64::consts::FRAC_1_SQRT_2 * previous {
                break;
            }
        }
        if after > 1e-10 * before {
            t.v.iter_mut().for_each(|x| *x /= after);
            t.av.iter_mut().for_each(|x| *x /= after);
            basis.push(t);
        }
    }
    basis
}

/// The smallest eigenvalue of the Hermitian Qᴴ A Q (Q M-orthonormal) and
/// its unit coefficient vector.
fn smallest_ritz_pair(basis: &[Trial]) -> (f64, Vec<Complex>) {
    let d = basis.len();
    let dot = |x: &[f64], y: &[f64]| as_complex(x).iter().zip(as_complex(y)).map(|(x, y)| x.conj() * y).sum::<Complex>();
    // Qᴴ A Q is Hermitian: its upper triangle is all the solver reads.
    let mut h = DMatrix::<Complex>::zeros(d, d);
    for i in 0..d {
        for j in i..d {
            h[(i, j)] = dot(&basis[i].v, &basis[j].av);
        }
    }
    smallest_hermitian_pair(&h)
}

/// The smallest eigenvalue of a small Hermitian matrix (its upper triangle
/// read, its diagonal taken as real) and a unit eigenvector, from the real
/// symmetric form [[X, −Y], [Y, X]].
fn smallest_hermitian_pair(h: &DMatrix<Complex>) -> (f64, Vec<Complex>) {
    let d = h.nrows();
    let entry = |i: usize, j: usize| match i.cmp(&j) {
        std::cmp::Ordering::Less => h[(i, j)],
        std::cmp::Ordering::Equal => Complex::new(h[(i, i)].re, 0.0),
        std::cmp::Ordering::Greater => h[(j, i)].conj(),
    };
    let real = DMatrix::from_fn(2 * d, 2 * d, |i, j| {
        let entry = entry(i % d, j % d);
        match (i < d, j < d) {
            (true, true) | (false, false) => entry.re,
            (true, false) => -entry.im,
            (false, true) => entry.im,
        }
    });
    let eig = SymmetricEigen::new(real);
    let k = (0..2 * d).min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b])).unwrap_or(0);
    let c = (0..d).map(|i| Complex::new(eig.eigenvectors[(i, k)], eig.eigenvectors[(i + d, k)])).collect();
    (eig.eigenvalues[k], c)
}

/// The Gram matrix G = Vᴴ M V and the projection H = Vᴴ (A V) of `D` trial
/// vectors and their products, upper triangles, in one pass over them.
fn projections<const D: usize>(mass: &[f64], v: [&[f64]; D], av: [&[f64]; D]) -> ([[Complex; D]; D], [[Complex; D]; D]) {
    let v = v.map(as_complex);
    let av = av.map(as_complex);
    let zero = Complex::new(0.0, 0.0);
    let (mut g, mut h) = ([[zero; D]; D], [[zero; D]; D]);
    for (k, &m) in mass.iter().enumerate() {
        let vk: [Complex; D] = std::array::from_fn(|i| v[i][k]);
        let ak: [Complex; D] = std::array::from_fn(|i| av[i][k]);
        for i in 0..D {
            let left = vk[i].conj();
            for j in i..D {
                g[i][j] += left * vk[j] * m;
                h[i][j] += left * ak[j];
            }
        }
    }
    (g, h)
}

/// Smallest Cholesky pivot of the scaled Gram matrix (whose diagonal is 1)
/// accepted by [`generalized_ritz_pair`]: below it the trial vectors are
/// too close to dependent for the Rayleigh–Ritz step to keep its digits, and
/// the iteration M-orthonormalizes them explicitly instead.
const MIN_GRAM_PIVOT: f64 = 1e-6;

/// The smallest Ritz pair of the pencil (H, G) ([`projections`]): θ and
/// coefficients c with H c = θ G c, cᴴ G c = 1. The basis is scaled to a
/// unit Gram diagonal, G = L Lᴴ factored, and the Hermitian L⁻¹ H L⁻ᴴ solved;
/// `None` when a pivot falls below [`MIN_GRAM_PIVOT`].
fn generalized_ritz_pair<const D: usize>(g: &[[Complex; D]; D], h: &[[Complex; D]; D]) -> Option<(f64, [Complex; D])> {
    let mut scale = [0.0; D];
    for i in 0..D {
        let d = g[i][i].re;
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        scale[i] = 1.0 / d.sqrt();
    }
    let upper = |m: &[[Complex; D]; D], i: usize, j: usize| {
        let e = if i <= j { m[i][j] } else { m[j][i].conj() };
        e * (scale[i] * scale[j])
    };
    // G = L Lᴴ, L lower.
    let zero = Complex::new(0.0, 0.0);
    let mut l = [[zero; D]; D];
    for j in 0..D {
        let pivot = 1.0 - l[j][..j].iter().map(|e| e.norm_sqr()).sum::<f64>();
        if !(pivot >= MIN_GRAM_PIVOT) {
            return None;
        }
        l[j][j] = Complex::new(pivot.sqrt(), 0.0);
        for i in j + 1..D {
            let sum = (0..j).fold(upper(g, i, j), |sum, k| sum - l[i][k] * l[j][k].conj());
            l[i][j] = sum / l[j][j].re;
        }
    }
    // L⁻¹, lower, by forward substitution, row by row.
    let mut inverse = [[zero; D]; D];
    for i in 0..D {
        inverse[i] = std::array::from_fn(|col| match col.cmp(&i) {
            std::cmp::Ordering::Greater => zero,
            std::cmp::Ordering::Equal => Complex::new(1.0 / l[i][i].re, 0.0),
            std::cmp::Ordering::Less => (col..i).fold(zero, |sum, k| sum - l[i][k] * inverse[k][col]) / l[i][i].re,
        });
    }
    // L⁻¹ H L⁻ᴴ, Hermitian.
    let reduced = DMatrix::from_fn(D, D, |i, j| {
        let mut sum = zero;
        for a in 0..=i {
            for b in 0..=j {
                sum += inverse[i][a] * upper(h, a, b) * inverse[j][b].conj();
            }
        }
        sum
    });
    let (theta, y) = smallest_hermitian_pair(&reduced);
    // c = S L⁻ᴴ y.
    let c = std::array::from_fn(|i| (i..D).fold(zero, |sum, k| sum + inverse[k][i].conj() * y[k]) * scale[i]);
    Some((theta, c))
}

/// The step x ← c₀ x + c₁ w + c₂ p, p ← c₁ w + c₂ p (and their products
/// alike), and the new residual r = A x − θ M x, in one pass; returns
/// ‖r‖²_{M⁻¹}.
fn step(c: [Complex; 3], theta: f64, mass: &[f64], x: &mut Trial, w: &Trial, p: &mut Trial, r: &mut [f64]) -> f64 {
    let (xv, xa) = (as_complex_mut(&mut x.v), as_complex_mut(&mut x.av));
    let (pv, pa) = (as_complex_mut(&mut p.v), as_complex_mut(&mut p.av));
    let (wv, wa) = (as_complex(&w.v), as_complex(&w.av));
    let r = as_complex_mut(r);
    let mut norm = 0.0;
    for k in 0..mass.len() {
        let new_p = c[1] * wv[k] + c[2] * pv[k];
        let new_pa = c[1] * wa[k] + c[2] * pa[k];
        let new_x = c[0] * xv[k] + new_p;
        let new_xa = c[0] * xa[k] + new_pa;
        (pv[k], pa[k], xv[k], xa[k]) = (new_p, new_pa, new_x, new_xa);
        let residual = new_xa - new_x * (theta * mass[k]);
        r[k] = residual;
        norm += residual.norm_sqr() / mass[k];
    }
    norm
}

/// A x − σ M x.
fn residual(x: &Trial, value: f64, mass: &[f64]) -> Vec<f64> {
    let mut r = x.av.clone();
    as_complex_mut(&mut r).iter_mut().zip(as_complex(&x.v)).zip(mass).for_each(|((r, x), m)| *r -= x * (value * m));
    r
}

/// Σ_j c_j v_j over the trial vectors from index `from` on, and the same of their products.
fn combine(basis: &[Trial], c: &[Complex], from: usize) -> Trial {
    let n = basis.first().map_or(0, |t| t.v.len());
    let mut out = Trial { v: vec![0.0; n], av: vec![0.0; n] };
    for (t, &c) in basis.iter().zip(c).skip(from) {
        axpy(c, &t.v, &mut out.v);
        axpy(c, &t.av, &mut out.av);
    }
    out
}

/// The smallest eigenpair of A x = σ M x for A Hermitian positive
/// semi-definite, given by the lower triangle `lower` of its complex form,
/// and M = diag(`mass`) (one positive weight per complex unknown).
///
/// `preconditioner` approximates (A + s M)⁻¹ on interleaved vectors (e.g.
/// the complex multigrid of a vector Laplacian); it should commute with
/// multiplication by i, as the complex hierarchies do. Stops as
/// [`super::smallest_eigenpairs`] does: on the relative eigen-residual
/// `options.tolerance` (with the same spectrum unit σ₀, counted over the
/// real form) or, with `options.energy_tolerance`, once σ has settled as
/// [`EigenOptions::energy_tolerance`] describes. `options.shift` and
/// `options.extra_vectors` are not used.
pub fn smallest_hermitian_eigenpair(
    lower: &ComplexCsr,
    mass: &[f64],
    options: &EigenOptions,
    preconditioner: &dyn Preconditioner,
) -> Result<HermitianEigenpair, SolveError> {
    lobpcg(lower, mass, options, preconditioner, None)
}

/// [`smallest_hermitian_eigenpair`] with a preconditioner built from
/// exactly B = A + diag(`correction`) (the real form's diagonal, two entries
/// per complex unknown), such as the smoothest field's multigrid of
/// L^∇ + sM: when it returns B w from its last sweep
/// ([`Preconditioner::apply_with_product`]) the iteration takes
/// A w = B w − c∘w instead of multiplying by A, one product per iteration fewer.
pub(crate) fn smallest_hermitian_eigenpair_corrected(
    lower: &ComplexCsr,
    mass: &[f64],
    options: &EigenOptions,
    preconditioner: &dyn Preconditioner,
    correction: &[f64],
) -> Result<HermitianEigenpair, SolveError> {
    if correction.len() != 2 * lower.rows() {
        return Err(SolveError::DimensionMismatch(format!(
            "a product correction of length {} for {} complex unknowns",
            correction.len(),
            lower.rows()
        )));
    }
    lobpcg(lower, mass, options, preconditioner, Some(correction))
}

/// The complex LOBPCG of [`smallest_hermitian_eigenpair`], with the
/// diagonal by which the preconditioner's matrix differs from A when its
/// products may stand in for A's.
fn lobpcg(
    lower: &ComplexCsr,
    mass: &[f64],
    options: &EigenOptions,
    preconditioner: &dyn Preconditioner,
    correction: Option<&[f64]>,
) -> Result<HermitianEigenpair, SolveError> {
    let n = lower.rows();
    if lower.cols() != n || mass.len() != n {
        return Err(SolveError::DimensionMismatch(format!("A is {}x{} and M has {} entries", n, lower.cols(), mass.len())));
    }
    if n == 0 {
        return Err(SolveError::DimensionMismatch("cannot find an eigenpair of an empty problem".into()));
    }
    if mass.iter().any(|m| !(*m > 0.0 && m.is_finite())) {
        return Err(SolveError::NonFinite("mass matrix (entries must be positive)"));
    }
    if lower.data().iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(SolveError::NonFinite("matrix"));
    }
    let multiply = |x: &[f64]| {
        let mut y = vec![0.0; x.len()];
        hermitian_spmv(lower, as_complex(x), as_complex_mut(&mut y));
        y
    };
    // σ₀ of the real form: mean diagonal over Σ M, each counted twice.
    let diagonal_sum: f64 = lower.outer_iterator().enumerate().map(|(i, row)| row.get(i).map_or(0.0, |v| v.re)).sum();
    let unit = Some(diagonal_sum / n as f64 / (2.0 * mass.iter().sum::<f64>())).filter(|u| *u > 0.0 && u.is_finite()).unwrap_or(1.0);
    // The smallest Ritz vector of the preconditioner's coarse modes, or a
    // deterministic, well-spread vector (the real solver's first) without them.
    let modes: Vec<Trial> = preconditioner
        .eigen_start(mass, START_MODES)
        .into_iter()
        .filter(|v| v.len() == 2 * n && v.iter().all(|x| x.is_finite()))
        .map(|v| Trial { av: multiply(&v), v })
        .collect();
    let basis = orthonormalize(mass, modes);
    let mut x = if basis.is_empty() {
        let start: Vec<f64> = (0..2 * n).map(|i| ((i + 1) as f64 * 3.0 * 0.618_033_988_749_895).fract() - 0.5).collect();
        let start_product = multiply(&start);
        orthonormalize(mass, vec![Trial { v: start, av: start_product }])
            .pop()
            .ok_or(SolveError::DimensionMismatch("the start vector vanished".into()))?
    } else {
        let (_, c) = smallest_ritz_pair(&basis);
        combine(&basis, &c, 0)
    };
    let mut p: Option<Trial> = None;
    // xᴴ A x, an unweighted product.
    let mut value: f64 = x.v.iter().zip(&x.av).map(|(a, b)| a * b).sum();
    let mut r = residual(&x, value, mass);
    let mut energy_test = EnergyTest::new(options.energy_tolerance);
    let mut worst = f64::INFINITY;
    for iteration in 1..=options.max_iterations {
        let mut w = vec![0.0; 2 * n];
        // A w = B w − c∘w from the preconditioner's product B w, when it gives one.
        let aw = match correction {
            Some(c) => {
                let mut product = vec![0.0; 2 * n];
                if preconditioner.apply_with_product(&r, &mut w, &mut product, None) {
                    product.iter_mut().zip(c).zip(&w).for_each(|((p, c), w)| *p -= c * w);
                    product
                } else {
                    multiply(&w)
                }
            }
            None => {
                preconditioner.apply(&r, &mut w);
                multiply(&w)
            }
        };
        let w = Trial { v: w, av: aw };
        // Rayleigh–Ritz on span[x, w, p] from its Gram and projected
        // matrices (two fused passes over the vectors), or, on the first
        // step (no p yet) and when they are too close to dependent, on an
        // explicitly M-orthonormalized basis.
        let ritz = p.as_ref().and_then(|p| {
            let (g, h) = projections(mass, [&x.v, &w.v, &p.v], [&x.av, &w.av, &p.av]);
            generalized_ritz_pair(&g, &h)
        });
        let norm_squared = match (ritz, p.as_mut()) {
            (Some((theta, c)), Some(search)) => {
                value = theta;
                step(c, theta, mass, &mut x, &w, search, &mut r)
            }
            _ => {
                let mut candidates = vec![x, w];
                candidates.extend(p.take());
                let basis = orthonormalize(mass, candidates);
                let (theta, c) = smallest_ritz_pair(&basis);
                x = combine(&basis, &c, 0);
                p = (basis.len() > 1).then(|| combine(&basis, &c, 1));
                value = theta;
                r = residual(&x, value, mass);
                as_complex(&r).iter().zip(mass).map(|(r, m)| r.norm_sqr() / m).sum::<f64>()
            }
        };
        // The next step's residual, whose ‖·‖_{M⁻¹} is this step's test.
        worst = norm_squared.sqrt() / value.abs().max(unit);
        if worst <= options.tolerance || energy_test.settled(value, worst, unit) {
            return Ok(HermitianEigenpair { value, vector: x.v, iterations: iteration });
        }
    }
    Err(SolveError::EigenNotConverged { iterations: options.max_iterations, residual: worst, tolerance: options.tolerance })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vector within 10⁻⁹ of the first loses nine digits to cancellation:
    /// one Gram–Schmidt pass leaves it about 10⁻⁷ off orthogonal, the
    /// repeated pass restores working precision. The products follow.
    #[test]
    fn a_nearly_dependent_vector_is_orthogonalized_again() {
        let n = 500;
        let m: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
        let x: Vec<f64> = (0..2 * n).map(|i| ((i * 37 % 101) as f64 / 50.0 - 1.0).sin()).collect();
        let y: Vec<f64> = (0..2 * n).map(|i| ((i * 53 % 97) as f64 / 40.0 - 1.0).cos()).collect();
        let near: Vec<f64> = x.iter().zip(&y).map(|(x, y)| x + 1e-9 * y).collect();
        // Products of the diagonal operator 2 + (i mod 3), to check they are transformed alike.
        let times = |v: &[f64]| -> Vec<f64> { v.iter().enumerate().map(|(i, x)| (2.0 + (i / 2 % 3) as f64) * x).collect() };
        let candidates = vec![Trial { av: times(&x), v: x }, Trial { av: times(&near), v: near }];
        let basis = orthonormalize(&m, candidates);
        assert_eq!(basis.len(), 2);
        let overlap = m_dot(&m, &basis[0].v, &basis[1].v).norm();
        // Measured 8e-18; one pass leaves 1e-7.
        assert!(overlap < 1e-15, "overlap {overlap:.1e}");
        for t in &basis {
            assert!((m_dot(&m, &t.v, &t.v).re - 1.0).abs() < 1e-12);
            let expected = times(&t.v);
            let error = t.av.iter().zip(&expected).fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
            // Measured 2e-8: the cancellation's rounding, scaled up by 10⁹.
            assert!(error < 4e-8, "product off by {error:.1e}");
        }
    }

    /// The small Hermitian eigenproblem of every Rayleigh–Ritz step returns
    /// an eigenvector of the matrix itself, not of its conjugate (which has
    /// the same eigenvalues): H = Q diag(1, 2, 3, 4) Qᴴ with Q a product of
    /// complex plane rotations, so θ = 1 and H c = c.
    #[test]
    fn the_ritz_pair_of_a_complex_matrix_is_its_own_eigenpair() {
        let d = 4;
        let mut q = DMatrix::<Complex>::identity(d, d);
        for (i, j, angle, phase) in [(0, 1, 0.7, 0.9f64), (1, 2, -0.4, 2.1), (0, 3, 1.1, -1.3), (2, 3, 0.5, 0.4)] {
            let mut g = DMatrix::<Complex>::identity(d, d);
            let (c, s) = (f64::cos(angle), f64::sin(angle));
            let e = Complex::new(phase.cos(), phase.sin());
            (g[(i, i)], g[(i, j)], g[(j, i)], g[(j, j)]) = (Complex::new(c, 0.0), -e.conj() * s, e * s, Complex::new(c, 0.0));
            q *= g;
        }
        let h = &q * DMatrix::from_diagonal(&nalgebra::DVector::from_fn(d, |i, _| Complex::new(i as f64 + 1.0, 0.0))) * q.adjoint();
        assert!(h.iter().any(|z| z.im.abs() > 0.1), "a matrix with complex entries");
        let (theta, c) = smallest_hermitian_pair(&h);
        let c = nalgebra::DVector::from_vec(c);
        let residual = (&h * &c - &c * Complex::new(theta, 0.0)).norm();
        assert!((theta - 1.0).abs() < 1e-13 && (c.norm() - 1.0).abs() < 1e-13, "θ = {theta}, ‖c‖ = {}", c.norm());
        assert!(residual < 1e-13, "‖H c − θ c‖ = {residual:.1e}");
    }

    /// Three trial vectors of a diagonal Hermitian operator, and their products.
    fn trials(n: usize, third: impl Fn(&[f64], &[f64]) -> Vec<f64>) -> (Vec<f64>, Vec<Trial>) {
        let m: Vec<f64> = (0..n).map(|i| 0.5 + (i % 5) as f64).collect();
        let x: Vec<f64> = (0..2 * n).map(|i| ((i * 37 % 101) as f64 / 50.0 - 1.0).sin()).collect();
        let y: Vec<f64> = (0..2 * n).map(|i| ((i * 53 % 97) as f64 / 40.0 - 1.0).cos()).collect();
        let z = third(&x, &y);
        let times = |v: &[f64]| -> Vec<f64> { v.iter().enumerate().map(|(i, x)| (1.0 + (i / 2 % 9) as f64).powi(2) * x).collect() };
        (m, [x, y, z].into_iter().map(|v| Trial { av: times(&v), v }).collect())
    }

    /// The fused Rayleigh–Ritz step (Gram and projected matrices, scaled
    /// Cholesky) finds the Ritz pair that explicit M-orthonormalization
    /// finds, with coefficients of unit M-norm.
    #[test]
    fn the_gram_rayleigh_ritz_step_matches_the_orthonormalized_one() {
        let (m, t) = trials(300, |x, y| x.iter().zip(y).enumerate().map(|(i, (x, y))| 0.3 * x - 2.0 * y + (i as f64).cos()).collect());
        let (g, h) = projections(&m, [&t[0].v, &t[1].v, &t[2].v], [&t[0].av, &t[1].av, &t[2].av]);
        let (theta, c) = generalized_ritz_pair(&g, &h).expect("a well-conditioned basis");
        let reference = smallest_ritz_pair(&orthonormalize(&m, t.iter().map(|t| Trial { v: t.v.clone(), av: t.av.clone() }).collect()));
        assert!((theta - reference.0).abs() <= 1e-12 * reference.0, "θ {theta} against {}", reference.0);
        let mut x = vec![0.0; t[0].v.len()];
        for (t, &c) in t.iter().zip(&c) {
            axpy(c, &t.v, &mut x);
        }
        let norm = m_dot(&m, &x, &x).re;
        assert!((norm - 1.0).abs() < 1e-12, "‖x‖²_M = {norm}");
        let mut ax = vec![0.0; x.len()];
        for (t, &c) in t.iter().zip(&c) {
            axpy(c, &t.av, &mut ax);
        }
        let quotient = m_dot(&vec![1.0; m.len()], &x, &ax).re;
        assert!((quotient - theta).abs() <= 1e-12 * theta, "xᴴAx {quotient} against θ {theta}");
    }

    /// A trial vector within 10⁻⁴ of the span of the others (pivot ~10⁻⁸)
    /// is refused, so that the iteration orthonormalizes explicitly.
    #[test]
    fn a_nearly_dependent_trial_basis_is_left_to_explicit_orthonormalization() {
        let (m, t) = trials(300, |x, y| x.iter().zip(y).enumerate().map(|(i, (x, y))| x + y + 1e-4 * (i as f64).sin()).collect());
        let (g, h) = projections(&m, [&t[0].v, &t[1].v, &t[2].v], [&t[0].av, &t[1].av, &t[2].av]);
        assert!(generalized_ritz_pair(&g, &h).is_none());
        // At 10⁻² off the span (pivot ~10⁻⁴) the step is taken.
        let (m, t) = trials(300, |x, y| x.iter().zip(y).enumerate().map(|(i, (x, y))| x + y + 1e-2 * (i as f64).sin()).collect());
        let (g, h) = projections(&m, [&t[0].v, &t[1].v, &t[2].v], [&t[0].av, &t[1].av, &t[2].av]);
        assert!(generalized_ritz_pair(&g, &h).is_some());
    }

    /// With the diagonal of the multigrid's matrix L + sM, the products of its
    /// last sweeps stand in for L's: the same eigenpair as multiplying by L,
    /// in as many iterations, with a Rayleigh quotient measured here (not by
    /// the solver) that matches the value it reports.
    #[test]
    fn the_multigrids_products_stand_in_for_the_matrix() {
        let mesh = crate::generate::scan_like(&crate::generate::cube_sphere(8));
        let connection = crate::vector::Connection::levi_civita(&mesh).unwrap();
        let l = crate::vector::vector_laplacian(&mesh, &connection, 1.0, 4).unwrap();
        let areas = crate::dec::vertex_areas(&mesh);
        let mass: Vec<f64> = areas.iter().flat_map(|&a| [a, a]).collect();
        let lower = crate::sparse::exact_hermitian_lower(&l).unwrap();
        // The multigrid's matrix is L + diag(correction), correction = 0.05 M.
        let correction: Vec<f64> = mass.iter().map(|m| 0.05 * m).collect();
        let amg = crate::solve::Amg::new(&(&l + &crate::sparse::diagonal(&correction)), &crate::solve::AmgOptions::vector()).unwrap();
        let options = EigenOptions { tolerance: 1e-9, ..EigenOptions::default() };
        let multiplied = smallest_hermitian_eigenpair(&lower, &areas, &options, &amg).unwrap();
        let swept = smallest_hermitian_eigenpair_corrected(&lower, &areas, &options, &amg, &correction).unwrap();
        let short = smallest_hermitian_eigenpair_corrected(&lower, &areas, &options, &amg, &correction[1..]);
        assert!(matches!(short, Err(SolveError::DimensionMismatch(_))), "{short:?}");
        eprintln!(
            "σ = {:.15} in {} iterations, multiplied {:.15} in {}",
            swept.value, swept.iterations, multiplied.value, multiplied.iterations
        );
        assert!((swept.value - multiplied.value).abs() <= 1e-12 * multiplied.value);
        assert!(swept.iterations.abs_diff(multiplied.iterations) <= 1, "{} against {} iterations", swept.iterations, multiplied.iterations);
        let x = &swept.vector;
        let lx = crate::sparse::mul_vec(&l, x);
        let quotient: f64 = x.iter().zip(&lx).map(|(a, b)| a * b).sum::<f64>() / x.iter().zip(&mass).map(|(x, m)| m * x * x).sum::<f64>();
        assert!((quotient - swept.value).abs() <= 1e-12 * swept.value, "Rayleigh quotient {quotient} against {}", swept.value);
    }
}
