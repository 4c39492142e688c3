//! Smoothed-aggregation algebraic multigrid (SA-AMG) as a V-cycle
//! preconditioner for scalar Laplacian-type matrices (L, L + εM, M + tL,
//! Dirichlet-reduced L).
//!
//! References: Vaněk, Mandel & Brezina, *Algebraic multigrid by smoothed
//! aggregation for second and fourth order elliptic problems*, Computing 56,
//! 1996; Stüben, *A review of algebraic multigrid*, J. Comput. Appl. Math.
//! 128, 2001.
//!
//! Commentary: strength of connection |a_ij| ≥ θ √(a_ii a_jj); greedy
//! aggregation in three passes; piecewise-constant tentative prolongator
//! smoothed by one damped Jacobi step, ω = 4 / (3 ρ(D⁻¹A)); Galerkin coarse
//! operators PᵗAP; one forward Gauss–Seidel sweep before and one backward
//! sweep after the coarse correction, so the V-cycle is symmetric (as CG
//! needs); a dense Cholesky factorization (ours) on the coarsest level, with a
//! tiny diagonal regularization so that singular (closed-mesh) Laplacians work.

use super::Preconditioner;
use crate::error::SolveError;
use crate::sparse::{diagonal_of, spmv, Csr};

/// Options of [`Amg::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct AmgOptions {
    /// Strength threshold θ. Default 0.08.
    pub strength_threshold: f64,
    /// Stop coarsening below this many unknowns. Default 400.
    pub max_coarse: usize,
    /// At most this many levels. Default 25.
    pub max_levels: usize,
}

impl Default for AmgOptions {
    fn default() -> Self {
        Self { strength_threshold: 0.08, max_coarse: 400, max_levels: 25 }
    }
}

#[derive(Debug, Clone)]
struct Level {
    a: Csr,
    diagonal: Vec<f64>,
    p: Csr,
    r: Csr,
}

/// The multigrid hierarchy; `apply` runs one symmetric V-cycle.
#[derive(Debug, Clone)]
pub struct Amg {
    levels: Vec<Level>,
    coarse_size: usize,
    /// Row-major lower Cholesky factor of the coarsest matrix (regularized).
    coarse_factor: Vec<f64>,
}

/// Greedy aggregation; returns the aggregate of every row and their count.
fn aggregate(a: &Csr, diag: &[f64], theta: f64) -> (Vec<u32>, usize) {
    let n = a.rows();
    let strong = |i: usize| {
        a.outer_view(i).into_iter().flat_map(move |row| {
            row.iter()
                .filter(move |&(j, &v)| j != i && v.abs() >= theta * (diag[i] * diag[j]).abs().sqrt())
                .map(|(j, _)| j)
                .collect::<Vec<_>>()
        })
    };
    const NONE: u32 = u32::MAX;
    let mut agg = vec![NONE; n];
    let mut count = 0u32;
    // Pass 1: a root whose strong neighbours are all free takes them.
    for i in 0..n {
        if agg[i] != NONE {
            continue;
        }
        let neighbours: Vec<usize> = strong(i).collect();
        if neighbours.iter().all(|&j| agg[j] == NONE) {
            agg[i] = count;
            for &j in &neighbours {
                agg[j] = count;
            }
            count += 1;
        }
    }
    // Pass 2: join a strongly connected aggregate.
    let snapshot = agg.clone();
    for (i, slot) in agg.iter_mut().enumerate() {
        if *slot == NONE {
            if let Some(j) = strong(i).find(|&j| snapshot[j] != NONE) {
                *slot = snapshot[j];
            }
        }
    }
    // Pass 3: what is left forms new aggregates with its free strong neighbours.
    for i in 0..n {
        if agg[i] == NONE {
            agg[i] = count;
            for j in strong(i).collect::<Vec<_>>() {
                if agg[j] == NONE {
                    agg[j] = count;
                }
            }
            count += 1;
        }
    }
    (agg, count as usize)
}

/// Largest eigenvalue of D⁻¹A by power iteration (an estimate, from above for safety).
fn spectral_radius(a: &Csr, diag: &[f64]) -> f64 {
    let n = a.rows();
    let mut x: Vec<f64> = (0..n).map(|i| ((i * 7 + 3) % 11) as f64 / 11.0 + 0.5).collect();
    let mut y = vec![0.0; n];
    let mut rho = 1.0;
    for _ in 0..20 {
        spmv(a, &x, &mut y);
        y.iter_mut().zip(diag).for_each(|(y, d)| *y /= d);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        let xnorm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 || xnorm == 0.0 {
            break;
        }
        rho = norm / xnorm;
        x.iter_mut().zip(&y).for_each(|(x, y)| *x = y / norm);
    }
    1.1 * rho
}

impl Amg {
    /// Builds the hierarchy of a symmetric matrix with positive diagonal.
    pub fn new(a: &Csr, options: &AmgOptions) -> Result<Self, SolveError> {
        if a.rows() != a.cols() {
            return Err(SolveError::DimensionMismatch(format!("AMG needs a square matrix, got {}x{}", a.rows(), a.cols())));
        }
        let mut levels = Vec::new();
        let mut current = a.clone();
        while current.rows() > options.max_coarse && levels.len() + 1 < options.max_levels {
            let diag = diagonal_of(&current);
            if let Some(i) = diag.iter().position(|d| !(*d > 0.0)) {
                return Err(SolveError::Preconditioner(format!("AMG needs a positive diagonal; row {i} has {}", diag[i])));
            }
            let (agg, count) = aggregate(&current, &diag, options.strength_threshold);
            if count >= current.rows() {
                break;
            }
            // P = (I − ω D⁻¹ A) P₀ with P₀ the aggregate indicator.
            let omega = 4.0 / 3.0 / spectral_radius(&current, &diag);
            let n = current.rows();
            let p0 = crate::sparse::csr_from_parts((n, count), (0..=n as u32).collect(), agg.clone(), vec![1.0; n]);
            let ap0 = &current * &p0;
            let mut scaled = ap0.clone();
            let row_starts: Vec<u32> = scaled.indptr().raw_storage().to_vec();
            let values = scaled.data_mut();
            for row in 0..n {
                let s = omega / diag[row];
                values[row_starts[row] as usize..row_starts[row + 1] as usize].iter_mut().for_each(|v| *v *= -s);
            }
            let p = &p0 + &scaled;
            let r = p.transpose_view().to_csr();
            let coarse = &r * &(&current * &p);
            levels.push(Level { a: current, diagonal: diag, p, r });
            current = coarse;
        }
        let m = current.rows();
        let mut dense = vec![0.0; m * m];
        for (i, row) in current.outer_iterator().enumerate() {
            for (j, &v) in row.iter() {
                dense[i * m + j] = v;
            }
        }
        let scale = (0..m).map(|i| dense[i * m + i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        for i in 0..m {
            dense[i * m + i] += 1e-10 * scale;
        }
        // Dense Cholesky, lower factor in place.
        for j in 0..m {
            let mut d = dense[j * m + j];
            for k in 0..j {
                d -= dense[j * m + k] * dense[j * m + k];
            }
            if !(d > 0.0) {
                return Err(SolveError::Preconditioner("AMG coarse matrix is not positive definite".into()));
            }
            let d = d.sqrt();
            dense[j * m + j] = d;
            for i in j + 1..m {
                let mut s = dense[i * m + j];
                for k in 0..j {
                    s -= dense[i * m + k] * dense[j * m + k];
                }
                dense[i * m + j] = s / d;
            }
        }
        levels.push(Level { a: current, diagonal: Vec::new(), p: Csr::zero((0, 0)), r: Csr::zero((0, 0)) });
        Ok(Self { levels, coarse_size: m, coarse_factor: dense })
    }

    /// Number of levels (including the coarsest).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Unknowns per level, finest first.
    pub fn level_sizes(&self) -> Vec<usize> {
        self.levels.iter().map(|l| l.a.rows()).collect()
    }

    fn coarse_solve(&self, b: &[f64], x: &mut [f64]) {
        let (m, l) = (self.coarse_size, &self.coarse_factor);
        for i in 0..m {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i * m + k] * x[k];
            }
            x[i] = s / l[i * m + i];
        }
        for i in (0..m).rev() {
            let mut s = x[i];
            for k in i + 1..m {
                s -= l[k * m + i] * x[k];
            }
            x[i] = s / l[i * m + i];
        }
    }

    /// One Gauss–Seidel sweep on level `a`, forward or backward.
    fn gauss_seidel(a: &Csr, diag: &[f64], b: &[f64], x: &mut [f64], forward: bool) {
        let n = a.rows();
        let indptr = a.indptr();
        let indptr = indptr.raw_storage();
        let (indices, values) = (a.indices(), a.data());
        let mut sweep = |i: usize| {
            let mut s = b[i];
            for k in indptr[i] as usize..indptr[i + 1] as usize {
                let j = indices[k] as usize;
                if j != i {
                    s -= values[k] * x[j];
                }
            }
            x[i] = s / diag[i];
        };
        if forward {
            (0..n).for_each(&mut sweep);
        } else {
            (0..n).rev().for_each(&mut sweep);
        }
    }

    fn vcycle(&self, k: usize, b: &[f64], x: &mut [f64]) {
        if k + 1 == self.levels.len() {
            self.coarse_solve(b, x);
            return;
        }
        let level = &self.levels[k];
        x.iter_mut().for_each(|v| *v = 0.0);
        Self::gauss_seidel(&level.a, &level.diagonal, b, x, true);
        let mut r = vec![0.0; b.len()];
        spmv(&level.a, x, &mut r);
        r.iter_mut().zip(b).for_each(|(r, b)| *r = b - *r);
        let mut bc = vec![0.0; level.r.rows()];
        spmv(&level.r, &r, &mut bc);
        let mut xc = vec![0.0; bc.len()];
        self.vcycle(k + 1, &bc, &mut xc);
        let mut correction = vec![0.0; b.len()];
        spmv(&level.p, &xc, &mut correction);
        x.iter_mut().zip(&correction).for_each(|(x, c)| *x += c);
        Self::gauss_seidel(&level.a, &level.diagonal, b, x, false);
    }
}

impl Preconditioner for Amg {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        self.vcycle(0, r, z);
    }
}
