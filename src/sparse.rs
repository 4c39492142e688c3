//! The sparse matrix type of the crate and the few kernels the solvers need.
//!
//! Matrices are `sprs` CSR matrices with 32-bit indices ([`Csr`]): half the
//! index bandwidth of `usize`, and enough for meshes of hundreds of millions of
//! faces. `sprs` validates the structure when a matrix is built (indices
//! sorted and in range), so the products here index without bounds checks.

use sprs::CsMatI;

/// Compressed sparse row matrix of `f64` with `u32` indices.
pub type Csr = CsMatI<f64, u32>;

/// Builds a CSR matrix from parts that the caller guarantees are valid (sorted,
/// in-range indices, monotone `indptr`); checked by `sprs` all the same.
pub(crate) fn csr_from_parts(shape: (usize, usize), indptr: Vec<u32>, indices: Vec<u32>, values: Vec<f64>) -> Csr {
    CsMatI::try_new(shape, indptr, indices, values).unwrap_or_else(|(_, _, _, e)| unreachable!("internal CSR structure is invalid: {e}"))
}

/// The square diagonal matrix diag(values).
pub fn diagonal(values: &[f64]) -> Csr {
    let n = values.len();
    csr_from_parts((n, n), (0..=n as u32).collect(), (0..n as u32).collect(), values.to_vec())
}

/// y = A x for a CSR matrix (lengths checked by the caller: x.len() = cols, y.len() = rows).
pub fn spmv(a: &Csr, x: &[f64], y: &mut [f64]) {
    assert!(x.len() == a.cols() && y.len() == a.rows(), "spmv: dimension mismatch");
    let indptr = a.indptr();
    let indptr = indptr.raw_storage();
    let (indices, values) = (a.indices(), a.data());
    for (row, out) in y.iter_mut().enumerate() {
        let (start, end) = (indptr[row] as usize, indptr[row + 1] as usize);
        let mut sum = 0.0;
        for k in start..end {
            // SAFETY: sprs guarantees every index is < cols = x.len() and
            // indptr is monotone within indices.len() = values.len().
            unsafe {
                sum += values.get_unchecked(k) * x.get_unchecked(*indices.get_unchecked(k) as usize);
            }
        }
        *out = sum;
    }
}

/// x ↦ A x, allocating the result.
pub fn mul_vec(a: &Csr, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.rows()];
    spmv(a, x, &mut y);
    y
}

/// The diagonal entries of a square matrix (zero where absent).
pub fn diagonal_of(a: &Csr) -> Vec<f64> {
    let mut d = vec![0.0; a.rows().min(a.cols())];
    for (row, vec) in a.outer_iterator().enumerate() {
        if let Some(&v) = vec.get(row) {
            d[row] = v;
        }
    }
    d
}

/// max |A_ij − A_ji| over all entries, 0 for an exactly symmetric matrix.
pub fn asymmetry(a: &Csr) -> f64 {
    let t = a.transpose_view().to_csr();
    let diff = a - &t;
    diff.data().iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// C = A B (Gustavson's row-by-row product with a dense accumulator; rows
/// come out sorted). Faster than `sprs`'s generic product for the multigrid
/// setup's Galerkin products, which dominate it.
pub fn multiply(a: &Csr, b: &Csr) -> Csr {
    assert!(a.cols() == b.rows(), "multiply: dimension mismatch");
    let (a_ptr, a_idx, a_val) = (a.indptr(), a.indices(), a.data());
    let (b_ptr, b_idx, b_val) = (b.indptr(), b.indices(), b.data());
    let (a_ptr, b_ptr) = (a_ptr.raw_storage(), b_ptr.raw_storage());
    let cols = b.cols();
    let mut marker = vec![u32::MAX; cols];
    let mut accumulator = vec![0.0; cols];
    let mut indptr = Vec::with_capacity(a.rows() + 1);
    indptr.push(0u32);
    let mut indices: Vec<u32> = Vec::with_capacity(a.nnz() + b.nnz());
    let mut values: Vec<f64> = Vec::with_capacity(a.nnz() + b.nnz());
    for i in 0..a.rows() {
        let start = indices.len();
        for k in a_ptr[i] as usize..a_ptr[i + 1] as usize {
            let (row, scale) = (a_idx[k] as usize, a_val[k]);
            for m in b_ptr[row] as usize..b_ptr[row + 1] as usize {
                let j = b_idx[m] as usize;
                if marker[j] != i as u32 {
                    marker[j] = i as u32;
                    accumulator[j] = scale * b_val[m];
                    indices.push(j as u32);
                } else {
                    accumulator[j] += scale * b_val[m];
                }
            }
        }
        indices[start..].sort_unstable();
        values.extend(indices[start..].iter().map(|&j| accumulator[j as usize]));
        indptr.push(indices.len() as u32);
    }
    csr_from_parts((a.rows(), cols), indptr, indices, values)
}
