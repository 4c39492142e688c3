//! Start vectors for an eigen-solve preconditioned by a complex hierarchy:
//! the smallest modes of its coarsest level, prolongated to the finest.
//!
//! The coarsest Galerkin matrix Pᴴ (A + sM) P (P the product of the
//! prolongators) is the operator on the span of P, whose bottom modes are
//! those of the fine operator's smoothest fields as far as the aggregates
//! resolve them. With the lumped coarse mass (the diagonal of Pᴴ M P) the
//! pencil is solved densely, and its few smallest modes, prolongated, give
//! the eigen-solver a start that already lies near the bottom eigenspace:
//! on clustered spectra (symmetric meshes) the iteration no longer has to
//! sort the whole cluster out of a generic vector.

use crate::sparse::{spmv, Complex};
use nalgebra::{DMatrix, SymmetricEigen};
use sprs::CsMatI;

/// Coarsest levels larger than this (left by coarsening that stalled) give
/// no modes: their dense eigen-decomposition would cost more than it saves.
const MAX_MODE_LEVEL: usize = 120;

/// The `count` smallest modes of the pencil (Pᴴ A P, diag(Pᴴ M P)) on the
/// coarsest level `coarsest` below the `prolongators` (finest first),
/// prolongated to the finest level; empty when that level is too large, has
/// no mass, or nothing was coarsened.
pub(super) fn coarse_modes(
    prolongators: &[&CsMatI<Complex, u32>],
    coarsest: &CsMatI<Complex, u32>,
    mass: &[f64],
    count: usize,
) -> Vec<Vec<Complex>> {
    let k = coarsest.rows();
    if prolongators.is_empty() || k == 0 || k > MAX_MODE_LEVEL || prolongators[0].rows() != mass.len() {
        return Vec::new();
    }
    // The lumped mass, level by level: (Pᴴ M P)_jj = Σ_i m_i |P_ij|².
    let mut lumped = mass.to_vec();
    for p in prolongators {
        let mut coarse = vec![0.0; p.cols()];
        for (i, row) in p.outer_iterator().enumerate() {
            for (j, v) in row.iter() {
                coarse[j] += lumped[i] * v.norm_sqr();
            }
        }
        lumped = coarse;
    }
    if lumped.len() != k || lumped.iter().any(|m| !(*m > 0.0 && m.is_finite())) {
        return Vec::new();
    }
    // D^{-1/2} A_c D^{-1/2} in its real symmetric form [[X, −Y], [Y, X]]
    // (the real eigen-solver is in the build already; every complex mode
    // appears there twice, as z and i z).
    let scale: Vec<f64> = lumped.iter().map(|m| 1.0 / m.sqrt()).collect();
    let mut c = DMatrix::<f64>::zeros(2 * k, 2 * k);
    for (i, row) in coarsest.outer_iterator().enumerate() {
        for (j, &v) in row.iter().filter(|&(j, _)| j <= i) {
            for (a, b, z) in [(i, j, v), (j, i, v.conj())] {
                let e = z * (scale[a] * scale[b]);
                c[(a, b)] = e.re;
                c[(a + k, b + k)] = e.re;
                c[(a, b + k)] = -e.im;
                c[(a + k, b)] = e.im;
            }
        }
    }
    if c.iter().any(|x| !x.is_finite()) {
        return Vec::new();
    }
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..2 * k).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    // The complex modes in order, each once: a real eigenvector that lies in
    // the complex span of those kept (its partner i z) is skipped.
    let mut kept: Vec<Vec<Complex>> = Vec::with_capacity(count);
    for which in order {
        if kept.len() == count {
            break;
        }
        let column = eig.eigenvectors.column(which);
        let mut z: Vec<Complex> = (0..k).map(|i| Complex::new(column[i], column[i + k])).collect();
        for q in &kept {
            let overlap: Complex = q.iter().zip(&z).map(|(q, z)| q.conj() * z).sum();
            z.iter_mut().zip(q).for_each(|(z, q)| *z -= overlap * q);
        }
        let norm = z.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.5 {
            z.iter_mut().for_each(|z| *z /= norm);
            kept.push(z);
        }
    }
    kept.into_iter()
        .map(|z| {
            let mut x: Vec<Complex> = z.iter().zip(&scale).map(|(z, s)| z * *s).collect();
            for p in prolongators.iter().rev() {
                let mut fine = vec![Complex::default(); p.rows()];
                spmv(p, &x, &mut fine);
                x = fine;
            }
            x
        })
        .collect()
}
