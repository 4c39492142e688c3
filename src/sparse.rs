//! The sparse matrix type of the crate and the few kernels the solvers need.
//!
//! Matrices are `sprs` CSR matrices with 32-bit indices ([`Csr`]): half the
//! index bandwidth of `usize`, and enough for meshes of hundreds of millions of
//! faces. `sprs` validates the structure when a matrix is built (indices
//! sorted and in range), so the products here index without bounds checks.
//! `sprs` also admits an `indptr` that does not start at 0 (a view of a
//! larger matrix's rows); every kernel here reads row ranges through
//! `proper_indptr` (borrowed when it starts at 0), which subtracts that offset, so its unchecked indexing
//! stays within the index and value arrays for any matrix `sprs` accepts.
//! Matrices from outside the crate (JavaScript) go through [`csr_from_raw`],
//! which checks everything and names the first problem.
//!
//! The kernels are generic over [`Scalar`] (`f64` and [`Complex`]): the
//! n-direction vector Laplacian in vertex frames is a Hermitian complex
//! matrix written out in real 2×2 blocks αI + βJ (J the quarter turn), and
//! its multigrid stores it as [`ComplexCsr`], one complex entry per block
//! ([`complex_form`]).

use sprs::CsMatI;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// Compressed sparse row matrix of `f64` with `u32` indices.
pub type Csr = CsMatI<f64, u32>;

/// A complex number of `f64` (`#[repr(C)]`: re, im).
pub type Complex = nalgebra::Complex<f64>;

/// Compressed sparse row matrix of [`Complex`] with `u32` indices.
pub type ComplexCsr = CsMatI<Complex, u32>;

/// The entries the sparse kernels work on: `f64` and [`Complex`].
pub trait Scalar:
    Copy
    + Default
    + PartialEq
    + std::fmt::Debug
    + Send
    + Sync
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + 'static
{
    /// The complex conjugate (the value itself for reals).
    fn conj(self) -> Self;
    /// |x|².
    fn norm_sqr(self) -> f64;
    /// The real part.
    fn real(self) -> f64;
    /// x as this type.
    fn from_real(x: f64) -> Self;
    /// Σ_k `values[k] x[indices[k]]` over `start..end`, in independent
    /// partial sums: a single running sum makes every product wait for the
    /// previous addition (a chain of floating-point latencies, which bounds
    /// these loops more than memory does).
    ///
    /// # Safety
    /// `start..end` must lie within `values` and `indices`, and every index
    /// in it must be < `x.len()`.
    unsafe fn sparse_dot(values: &[Self], indices: &[u32], x: &[Self], start: usize, end: usize) -> Self;
    /// Σ_k a_k conj(b_k) over the common length, in independent partial sums.
    fn dot_conj(a: &[Self], b: &[Self]) -> Self;
}

impl Scalar for f64 {
    fn conj(self) -> Self {
        self
    }
    fn norm_sqr(self) -> f64 {
        self * self
    }
    fn real(self) -> f64 {
        self
    }
    fn from_real(x: f64) -> Self {
        x
    }
    /// Two interleaved partial sums.
    #[inline(always)]
    unsafe fn sparse_dot(values: &[Self], indices: &[u32], x: &[Self], start: usize, end: usize) -> Self {
        let term = |k: usize| *values.get_unchecked(k) * *x.get_unchecked(*indices.get_unchecked(k) as usize);
        let (mut even, mut odd) = (0.0, 0.0);
        let mut k = start;
        while k + 2 <= end {
            even += term(k);
            odd += term(k + 1);
            k += 2;
        }
        if k < end {
            even += term(k);
        }
        even + odd
    }
    fn dot_conj(a: &[Self], b: &[Self]) -> Self {
        let (mut even, mut odd) = (0.0, 0.0);
        let mut pairs_a = a.chunks_exact(2);
        let mut pairs_b = b.chunks_exact(2);
        for (p, q) in (&mut pairs_a).zip(&mut pairs_b) {
            even += p[0] * q[0];
            odd += p[1] * q[1];
        }
        for (p, q) in pairs_a.remainder().iter().zip(pairs_b.remainder()) {
            even += p * q;
        }
        even + odd
    }
}

impl Scalar for Complex {
    fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }
    fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    fn real(self) -> f64 {
        self.re
    }
    fn from_real(x: f64) -> Self {
        Complex::new(x, 0.0)
    }
    /// Σ a x = Σ re(a) (re x, im x) + Σ im(a) (−im x, re x): two pairs of
    /// sums, each pair one SIMD lane-pair operation (the compiler vectorizes
    /// this shape; 15–20 % faster than accumulating complex products).
    #[inline(always)]
    unsafe fn sparse_dot(values: &[Self], indices: &[u32], x: &[Self], start: usize, end: usize) -> Self {
        let (mut p0, mut p1, mut q0, mut q1) = (0.0, 0.0, 0.0, 0.0);
        for k in start..end {
            let (a, b) = (*values.get_unchecked(k), *x.get_unchecked(*indices.get_unchecked(k) as usize));
            p0 += a.re * b.re;
            p1 += a.re * b.im;
            q0 += a.im * b.im;
            q1 += a.im * b.re;
        }
        Complex::new(p0 - q0, p1 + q1)
    }
    /// Σ a conj(b) = Σ re(b) (re a, im a) + Σ im(b) (im a, −re a), as `sparse_dot`.
    fn dot_conj(a: &[Self], b: &[Self]) -> Self {
        let (mut p0, mut p1, mut q0, mut q1) = (0.0, 0.0, 0.0, 0.0);
        for (a, b) in a.iter().zip(b) {
            p0 += b.re * a.re;
            p1 += b.re * a.im;
            q0 += b.im * a.im;
            q1 += b.im * a.re;
        }
        Complex::new(p0 + q0, p1 - q1)
    }
}

/// Views interleaved (re, im) pairs as complex numbers.
pub fn as_complex(x: &[f64]) -> &[Complex] {
    assert!(x.len() % 2 == 0, "as_complex: odd length {}", x.len());
    // SAFETY: `Complex<f64>` is `#[repr(C)]` with fields (re, im), so it has
    // the size and alignment of `[f64; 2]`; the length is even.
    unsafe { std::slice::from_raw_parts(x.as_ptr().cast::<Complex>(), x.len() / 2) }
}

/// Views interleaved (re, im) pairs as complex numbers, mutably.
pub fn as_complex_mut(x: &mut [f64]) -> &mut [Complex] {
    assert!(x.len() % 2 == 0, "as_complex_mut: odd length {}", x.len());
    // SAFETY: as in `as_complex`; the borrow is unique.
    unsafe { std::slice::from_raw_parts_mut(x.as_mut_ptr().cast::<Complex>(), x.len() / 2) }
}

const _: () = assert!(std::mem::size_of::<Complex>() == 16 && std::mem::align_of::<Complex>() == std::mem::align_of::<f64>());

/// Builds a CSR matrix from parts that the caller guarantees are valid (sorted,
/// in-range indices, monotone `indptr`); checked by `sprs` all the same.
pub(crate) fn csr_from_parts<T: Scalar>(shape: (usize, usize), indptr: Vec<u32>, indices: Vec<u32>, values: Vec<T>) -> CsMatI<T, u32> {
    CsMatI::try_new(shape, indptr, indices, values).unwrap_or_else(|(_, _, _, e)| unreachable!("internal CSR structure is invalid: {e}"))
}

/// Builds a CSR matrix from raw parts given by a user, checking all of it:
/// `indptr` has rows + 1 entries, starts at 0, never decreases and ends at
/// nnz; `indices` and `values` have nnz entries; every column index is below
/// `cols`, and strictly increasing within its row; every value is finite.
/// The error names the first offending row, position or value.
pub fn csr_from_raw(shape: (usize, usize), indptr: Vec<u32>, indices: Vec<u32>, values: Vec<f64>) -> Result<Csr, String> {
    let (rows, cols) = shape;
    if indptr.len() != rows + 1 {
        return Err(format!("indptr has length {}, expected rows + 1 = {}", indptr.len(), rows + 1));
    }
    if indices.len() != values.len() {
        return Err(format!("{} indices but {} values", indices.len(), values.len()));
    }
    if indptr[0] != 0 {
        return Err(format!("indptr must start at 0, got indptr[0] = {}", indptr[0]));
    }
    if let Some(i) = indptr.windows(2).position(|w| w[1] < w[0]) {
        return Err(format!("indptr decreases at row {i}: indptr[{i}] = {} > indptr[{}] = {}", indptr[i], i + 1, indptr[i + 1]));
    }
    if indptr[rows] as usize != indices.len() {
        return Err(format!("indptr ends at {}, but there are {} indices (nnz)", indptr[rows], indices.len()));
    }
    for i in 0..rows {
        let row = &indices[indptr[i] as usize..indptr[i + 1] as usize];
        if let Some(&j) = row.iter().find(|&&j| j as usize >= cols) {
            return Err(format!("row {i} has column index {j}, but the matrix has {cols} columns"));
        }
        if let Some(w) = row.windows(2).find(|w| w[1] <= w[0]) {
            let what = if w[1] == w[0] { "a duplicate" } else { "an unsorted" };
            return Err(format!("row {i} has {what} column index ({} after {}); indices must increase within each row", w[1], w[0]));
        }
    }
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        let row = indptr.partition_point(|&p| p as usize <= k) - 1;
        return Err(format!("entry ({row}, {}) is {}; values must be finite", indices[k], values[k]));
    }
    Ok(csr_from_parts(shape, indptr, indices, values))
}

/// Calls `pair(a_ij, a_ji)` once for every unordered pair {i, j} with an
/// entry on either side (`None` for a side that stores none; a diagonal
/// entry is paired with itself), in one pass over a square matrix with
/// sorted rows and no transpose: the entries above the diagonal of row i
/// meet the entries of column i below the diagonal in row order, so each
/// row keeps a cursor to its next entry left of the diagonal. Stops at the
/// first pair for which `pair` returns false and returns false then.
fn all_mirrored_pairs<T: Scalar>(a: &CsMatI<T, u32>, mut pair: impl FnMut(Option<T>, Option<T>) -> bool) -> bool {
    let n = a.rows();
    let indptr = a.proper_indptr();
    let (indices, values) = (a.indices(), a.data());
    let mut cursor: Vec<usize> = indptr[..n].iter().map(|&p| p as usize).collect();
    for i in 0..n {
        let (start, end) = (indptr[i] as usize, indptr[i + 1] as usize);
        let diagonal = start + indices[start..end].partition_point(|&j| (j as usize) < i);
        // Entries left of the diagonal that no earlier row's upper entry met.
        for &v in &values[cursor[i]..diagonal] {
            if !pair(Some(v), None) {
                return false;
            }
        }
        for e in diagonal..end {
            let j = indices[e] as usize;
            if j == i {
                if !pair(Some(values[e]), Some(values[e])) {
                    return false;
                }
                continue;
            }
            // Row j's left entries before column i have no mirror in rows < i.
            let (row_end, mut c) = (indptr[j + 1] as usize, cursor[j]);
            while c < row_end && (indices[c] as usize) < i {
                if !pair(Some(values[c]), None) {
                    return false;
                }
                c += 1;
            }
            let mirror = (c < row_end && indices[c] as usize == i).then(|| {
                c += 1;
                values[c - 1]
            });
            cursor[j] = c;
            if !pair(Some(values[e]), mirror) {
                return false;
            }
        }
    }
    true
}

/// The first entry (i, j), i < j in row order, where a_ij and a_ji differ by
/// more than `relative` · max(|a_ij|, |a_ji|) (an entry stored on one side
/// only counts as 0 on the other), with both values; `None` for a symmetric
/// matrix. One pass over the entries; a matrix that fails it is merged
/// with its transpose to find the entry.
pub fn first_asymmetry(a: &Csr, relative: f64) -> Option<(usize, usize, f64, f64)> {
    // The usual answer, symmetric, from one pass without a transpose; the
    // merge with the transpose below only runs to name the entry.
    let close = |x: Option<f64>, y: Option<f64>| {
        let (x, y) = (x.unwrap_or(0.0), y.unwrap_or(0.0));
        (x - y).abs() <= relative * x.abs().max(y.abs())
    };
    if a.rows() == a.cols() && all_mirrored_pairs(a, close) {
        return None;
    }
    let t = a.transpose_view().to_csr();
    let (ap, tp) = (a.proper_indptr(), t.proper_indptr());
    let (ai, av, ti, tv) = (a.indices(), a.data(), t.indices(), t.data());
    for i in 0..a.rows() {
        // Merge row i of A with row i of Aᵗ (column i of A), both sorted.
        let (mut p, mut q) = (ap[i] as usize, tp[i] as usize);
        let (pe, qe) = (ap[i + 1] as usize, tp[i + 1] as usize);
        while p < pe || q < qe {
            let (jp, jq) = (if p < pe { ai[p] } else { u32::MAX }, if q < qe { ti[q] } else { u32::MAX });
            let j = jp.min(jq);
            let x = if jp == j { av[p] } else { 0.0 };
            let y = if jq == j { tv[q] } else { 0.0 };
            p += usize::from(jp == j);
            q += usize::from(jq == j);
            if (x - y).abs() > relative * x.abs().max(y.abs()) {
                return Some((i, j as usize, x, y));
            }
        }
    }
    None
}

/// The square diagonal matrix diag(values).
pub fn diagonal(values: &[f64]) -> Csr {
    let n = values.len();
    csr_from_parts((n, n), (0..=n as u32).collect(), (0..n as u32).collect(), values.to_vec())
}

/// y = A x for a CSR matrix (lengths checked by the caller: x.len() = cols, y.len() = rows).
pub fn spmv<T: Scalar>(a: &CsMatI<T, u32>, x: &[T], y: &mut [T]) {
    assert!(x.len() == a.cols() && y.len() == a.rows(), "spmv: dimension mismatch");
    let indptr = a.proper_indptr();
    let (indices, values) = (a.indices(), a.data());
    for (row, out) in y.iter_mut().enumerate() {
        // SAFETY: sprs guarantees every index is < cols = x.len(), and the
        // proper indptr is monotone within indices.len() = values.len().
        *out = unsafe { T::sparse_dot(values, indices, x, indptr[row] as usize, indptr[row + 1] as usize) };
    }
}

/// The lower triangle of a square matrix, diagonal included (the last entry
/// of each row when present).
pub fn lower_triangle<T: Scalar>(a: &CsMatI<T, u32>) -> CsMatI<T, u32> {
    let mut indptr = Vec::with_capacity(a.rows() + 1);
    indptr.push(0u32);
    let (mut indices, mut values) = (Vec::with_capacity(a.nnz() / 2 + a.rows()), Vec::with_capacity(a.nnz() / 2 + a.rows()));
    for (i, row) in a.outer_iterator().enumerate() {
        for (j, &v) in row.iter().take_while(|&(j, _)| j <= i) {
            indices.push(j as u32);
            values.push(v);
        }
        indptr.push(indices.len() as u32);
    }
    csr_from_parts((a.rows(), a.cols()), indptr, indices, values)
}

/// y = A x for a Hermitian A given by its lower triangle L (diagonal
/// included): y_i = Σ_{j≤i} l_ij x_j + Σ_{k>i} conj(l_ki) x_k, reading each
/// stored entry once for both of its uses, half the matrix of [`spmv`].
pub fn hermitian_spmv<T: Scalar>(lower: &CsMatI<T, u32>, x: &[T], y: &mut [T]) {
    assert!(lower.rows() == lower.cols() && x.len() == lower.cols() && y.len() == lower.rows(), "hermitian_spmv: dimension mismatch");
    let indptr = lower.proper_indptr();
    let (indices, values) = (lower.indices(), lower.data());
    y.fill(T::default());
    for i in 0..y.len() {
        let (start, end) = (indptr[i] as usize, indptr[i + 1] as usize);
        // SAFETY: sprs guarantees every index is < cols = x.len() = y.len(),
        // and the proper indptr is monotone within indices.len() = values.len().
        unsafe {
            let xi = *x.get_unchecked(i);
            let mut sum = T::default();
            for k in start..end {
                let (j, v) = (*indices.get_unchecked(k) as usize, *values.get_unchecked(k));
                sum += v * *x.get_unchecked(j);
                if j != i {
                    *y.get_unchecked_mut(j) += v.conj() * xi;
                }
            }
            *y.get_unchecked_mut(i) += sum;
        }
    }
}

/// x ↦ A x, allocating the result.
pub fn mul_vec(a: &Csr, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.rows()];
    spmv(a, x, &mut y);
    y
}

/// x ↦ Aᵀ x, allocating the result: each row of A scattered, without forming Aᵀ.
pub(crate) fn mul_transpose_vec(a: &Csr, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.cols()];
    for (row, &xi) in a.outer_iterator().zip(x) {
        if xi != 0.0 {
            for (j, &v) in row.iter() {
                y[j] += v * xi;
            }
        }
    }
    y
}

/// The (real parts of the) diagonal entries of a square matrix (zero where absent).
pub fn diagonal_of<T: Scalar>(a: &CsMatI<T, u32>) -> Vec<f64> {
    let mut d = vec![0.0; a.rows().min(a.cols())];
    for (row, vec) in a.outer_iterator().enumerate() {
        if let Some(&v) = vec.get(row) {
            d[row] = v.real();
        }
    }
    d
}

/// `m` with the rows and columns of the `fixed` unknowns replaced by the
/// identity's, keeping every stored entry (zeros included): definite where `m`
/// is definite on the free unknowns, and with the same pattern at every call,
/// so that one symbolic factorization serves them all.
pub fn with_identity_rows<T: Scalar>(m: &CsMatI<T, u32>, fixed: &[bool]) -> CsMatI<T, u32> {
    let mut out = m.clone();
    let indptr = m.indptr();
    let indptr = indptr.raw_storage();
    let indices = m.indices();
    let values = out.data_mut();
    for i in 0..m.rows() {
        for p in indptr[i] as usize..indptr[i + 1] as usize {
            let j = indices[p] as usize;
            if fixed[i] || fixed[j] {
                values[p] = if i == j { T::from_real(1.0) } else { T::default() };
            }
        }
    }
    out
}

/// max |A_ij − A_ji| over all entries (an entry stored on one side only
/// counts as 0 on the other), 0 for an exactly symmetric matrix, ∞ for one
/// that is not square. One pass, no transpose.
pub fn asymmetry(a: &Csr) -> f64 {
    if a.rows() != a.cols() {
        return f64::INFINITY;
    }
    let mut largest = 0.0f64;
    all_mirrored_pairs(a, |x, y| {
        largest = largest.max((x.unwrap_or(0.0) - y.unwrap_or(0.0)).abs());
        true
    });
    largest
}

/// C = A B (Gustavson's row-by-row product with a dense accumulator; rows
/// come out sorted). Faster than `sprs`'s generic product; the multigrid
/// setup's Galerkin products use `galerkin` (crate-internal), its prolongator smoothing this.
pub fn multiply<T: Scalar>(a: &CsMatI<T, u32>, b: &CsMatI<T, u32>) -> CsMatI<T, u32> {
    assert!(a.cols() == b.rows(), "multiply: dimension mismatch");
    let RowParts { indptr, indices, values } = gustavson(a, (&b.proper_indptr(), b.indices(), b.data()), b.cols(), true);
    csr_from_parts((a.rows(), b.cols()), indptr, indices, values)
}

/// The Galerkin product Pᴴ A P given R = Pᴴ: the rows of the intermediate
/// A P are left unsorted, which saves a sort of its longer rows. The result
/// is `multiply(r, &multiply(a, p))` exactly: each entry of C sums the same
/// products in the same order (R's row order), whatever the order of A P's
/// columns; C's rows come out sorted.
pub(crate) fn galerkin<T: Scalar>(r: &CsMatI<T, u32>, a: &CsMatI<T, u32>, p: &CsMatI<T, u32>) -> CsMatI<T, u32> {
    assert!(r.cols() == a.rows() && a.cols() == p.rows(), "galerkin: dimension mismatch");
    let ap = gustavson(a, (&p.proper_indptr(), p.indices(), p.data()), p.cols(), false);
    let RowParts { indptr, indices, values } = gustavson(r, (&ap.indptr, &ap.indices, &ap.values), p.cols(), true);
    csr_from_parts((r.rows(), p.cols()), indptr, indices, values)
}

/// The rows of a sparse matrix whose column indices need not be sorted.
struct RowParts<T> {
    indptr: Vec<u32>,
    indices: Vec<u32>,
    values: Vec<T>,
}

/// Gustavson's product A B with B given by its rows (row pointers, column
/// indices in any order within a row, values; `cols` columns), each row of
/// the result sorted when `sorted`.
fn gustavson<T: Scalar>(a: &CsMatI<T, u32>, (b_ptr, b_idx, b_val): (&[u32], &[u32], &[T]), cols: usize, sorted: bool) -> RowParts<T> {
    let (a_idx, a_val) = (a.indices(), a.data());
    let a_ptr = a.proper_indptr();
    let mut marker = vec![u32::MAX; cols];
    let mut accumulator = vec![T::default(); cols];
    let mut indptr = Vec::with_capacity(a.rows() + 1);
    indptr.push(0u32);
    let mut indices: Vec<u32> = Vec::with_capacity(a.nnz() + b_idx.len());
    let mut values: Vec<T> = Vec::with_capacity(a.nnz() + b_idx.len());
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
        if sorted {
            indices[start..].sort_unstable();
        }
        values.extend(indices[start..].iter().map(|&j| accumulator[j as usize]));
        indptr.push(indices.len() as u32);
    }
    RowParts { indptr, indices, values }
}

/// Aᴴ, the conjugate transpose.
pub fn adjoint<T: Scalar>(a: &CsMatI<T, u32>) -> CsMatI<T, u32> {
    a.transpose_view().to_csr().map(|v| v.conj())
}

/// A real 2n×2n matrix as n×n rows of 2×2 blocks (unknowns 2v, 2v+1 of node
/// v): each node's block columns, ascending, and the row-major blocks in the
/// same order.
pub(crate) struct BlockRows {
    pub(crate) indptr: Vec<u32>,
    pub(crate) indices: Vec<u32>,
    pub(crate) blocks: Vec<[f64; 4]>,
}

/// Gathers the 2×2 blocks of a square matrix of even size. The two rows of
/// a node are sorted, so their block columns are merged in order: no row is
/// sorted again and nothing is allocated per row.
pub(crate) fn block_rows(a: &Csr) -> BlockRows {
    assert!(a.rows() == a.cols() && a.rows() % 2 == 0, "block_rows: needs a square matrix of even size");
    let nodes = a.rows() / 2;
    let indptr_a = a.proper_indptr();
    let (columns, values) = (a.indices(), a.data());
    let mut indptr = Vec::with_capacity(nodes + 1);
    indptr.push(0u32);
    let (mut indices, mut blocks) = (Vec::with_capacity(a.nnz() / 4), Vec::<[f64; 4]>::with_capacity(a.nnz() / 4));
    for i in 0..nodes {
        let (mut p, even_end) = (indptr_a[2 * i] as usize, indptr_a[2 * i + 1] as usize);
        let (mut q, odd_end) = (even_end, indptr_a[2 * i + 2] as usize);
        while p < even_end || q < odd_end {
            let j = match (p < even_end, q < odd_end) {
                (true, true) => (columns[p] / 2).min(columns[q] / 2),
                (true, false) => columns[p] / 2,
                _ => columns[q] / 2,
            };
            let mut block = [0.0; 4];
            for (k, cursor, end) in [(0, &mut p, even_end), (1, &mut q, odd_end)] {
                while *cursor < end && columns[*cursor] / 2 == j {
                    block[2 * k + (columns[*cursor] % 2) as usize] = values[*cursor];
                    *cursor += 1;
                }
            }
            indices.push(j);
            blocks.push(block);
        }
        indptr.push(indices.len() as u32);
    }
    BlockRows { indptr, indices, blocks }
}

/// The complex form of a real 2n×2n matrix made of 2×2 blocks αI + βJ
/// (J = [[0, −1], [1, 0]], unknowns 2v and 2v+1 of node v): the n×n matrix of
/// entries α + iβ, and the defect max |A − (its complex form)| / max |A|.
///
/// Each block is projected to its αI + βJ part, (A + JᵗAJ)/2 overall, which
/// is symmetric positive definite whenever A is; the defect says how far A
/// was from that form (0 for the vector Laplacian, whose energy does not
/// change when every vector turns by the same angle in its frame).
pub fn complex_form(a: &Csr) -> (ComplexCsr, f64) {
    let BlockRows { indptr, indices, blocks } = block_rows(a);
    // Comparisons rather than f64::max, which wasm builds call libm's fmax
    // for (its NaN rule is not wasm's f64.max); NaN is skipped alike.
    let larger = |m: f64, x: f64| if x > m { x } else { m };
    let largest = a.data().iter().fold(0.0f64, |m, v| larger(m, v.abs()));
    let mut defect = 0.0f64;
    let values = blocks
        .iter()
        .map(|&[b00, b01, b10, b11]| {
            defect = larger(larger(defect, 0.5 * (b00 - b11).abs()), 0.5 * (b10 + b01).abs());
            Complex::new(0.5 * (b00 + b11), 0.5 * (b10 - b01))
        })
        .collect();
    let relative = if largest > 0.0 { defect / largest } else { 0.0 };
    let nodes = a.rows() / 2;
    (csr_from_parts((nodes, nodes), indptr, indices, values), relative)
}

/// The real 2n×2n form of a complex n×n matrix, the inverse of
/// [`complex_form`]: entry α + iβ becomes the block αI + βJ at unknowns
/// 2i, 2i+1 and 2j, 2j+1 (every stored entry four real ones, its zeros
/// included, so that the pattern is the one a 2×2-block assembly gives).
pub fn real_form(a: &ComplexCsr) -> Csr {
    let indptr_a = a.proper_indptr();
    let (columns, values) = (a.indices(), a.data());
    let mut indptr = Vec::with_capacity(2 * a.rows() + 1);
    indptr.push(0u32);
    let mut indices = Vec::with_capacity(4 * a.nnz());
    let mut data = Vec::with_capacity(4 * a.nnz());
    for i in 0..a.rows() {
        let row = indptr_a[i] as usize..indptr_a[i + 1] as usize;
        for half in 0..2 {
            for (&j, z) in columns[row.clone()].iter().zip(&values[row.clone()]) {
                indices.extend_from_slice(&[2 * j, 2 * j + 1]);
                data.extend_from_slice(&if half == 0 { [z.re, -z.im] } else { [z.im, z.re] });
            }
            indptr.push(indices.len() as u32);
        }
    }
    csr_from_parts((2 * a.rows(), 2 * a.cols()), indptr, indices, data)
}

/// The whole Hermitian matrix whose lower triangle (diagonal included) is
/// `lower`, the entries above the diagonal the conjugates of those below
/// (explicit zeros kept).
pub fn hermitian_from_lower(lower: &ComplexCsr) -> ComplexCsr {
    let upper = adjoint(lower);
    let (lower_ptr, upper_ptr) = (lower.proper_indptr(), upper.proper_indptr());
    let mut indptr = Vec::with_capacity(lower.rows() + 1);
    indptr.push(0u32);
    let mut indices = Vec::with_capacity(2 * lower.nnz());
    let mut values = Vec::with_capacity(2 * lower.nnz());
    for i in 0..lower.rows() {
        // Row i of the lower triangle holds columns up to i; row i of its
        // adjoint columns from i on, the diagonal again first.
        let below = lower_ptr[i] as usize..lower_ptr[i + 1] as usize;
        indices.extend_from_slice(&lower.indices()[below.clone()]);
        values.extend_from_slice(&lower.data()[below]);
        let above = upper_ptr[i] as usize..upper_ptr[i + 1] as usize;
        for (&j, &z) in upper.indices()[above.clone()].iter().zip(&upper.data()[above]) {
            if j as usize > i {
                indices.push(j);
                values.push(z);
            }
        }
        indptr.push(indices.len() as u32);
    }
    csr_from_parts(lower.shape(), indptr, indices, values)
}

/// The complex form of `a` when `a` is exactly the real form of a Hermitian
/// matrix (square of even size, 2×2 blocks αI + βJ with defect 0,
/// Hermitian). `None` otherwise. The first diagonal block is looked at
/// before anything is built, so that a scalar operator (whose first block is
/// not of that form) costs no more than that look.
pub fn exact_hermitian(a: &Csr) -> Option<ComplexCsr> {
    if a.rows() != a.cols() || a.rows() % 2 != 0 || a.rows() == 0 {
        return None;
    }
    let entry = |i: usize, j: usize| a.get(i, j).copied().unwrap_or(0.0);
    if entry(0, 0) != entry(1, 1) || entry(0, 1) != -entry(1, 0) {
        return None;
    }
    let (complex, defect) = complex_form(a);
    (defect == 0.0 && is_hermitian(&complex)).then_some(complex)
}

/// The lower triangle of [`exact_hermitian`], for [`hermitian_spmv`]: a
/// quarter of the stored entries and indices of `a`.
pub fn exact_hermitian_lower(a: &Csr) -> Option<ComplexCsr> {
    exact_hermitian(a).map(|complex| lower_triangle(&complex))
}

/// Whether a square matrix with sorted rows equals its conjugate transpose
/// exactly, entry for entry (explicit zeros included), in one pass
/// without a transpose.
pub fn is_hermitian<T: Scalar>(a: &CsMatI<T, u32>) -> bool {
    a.rows() == a.cols() && all_mirrored_pairs(a, |x, y| matches!((x, y), (Some(x), Some(y)) if y == x.conj()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An n × m matrix with `per_row` entries per row at scattered columns,
    /// each row's columns given out of order.
    fn scattered(n: usize, m: usize, per_row: usize, seed: usize) -> CsMatI<Complex, u32> {
        let mut triplets = sprs::TriMatI::<Complex, u32>::new((n, m));
        for i in 0..n {
            for k in 0..per_row {
                let j = (i * 7 + k * 13 + seed) % m;
                let x = ((i * 31 + k * 17 + seed) % 23) as f64 / 23.0 - 0.5;
                triplets.add_triplet(i, j, Complex::new(x, 0.3 * x + 0.1 * k as f64));
            }
        }
        triplets.to_csr()
    }

    /// The Galerkin product equals the two products it replaces exactly
    /// (pattern, sorted rows, which `csr_from_parts` checks, and values),
    /// and both equal the product of the dense matrices to rounding.
    #[test]
    fn the_galerkin_product_is_the_two_products() {
        let a = scattered(60, 60, 5, 1);
        let p = scattered(60, 17, 3, 2);
        let r = adjoint(&p);
        let fused = galerkin(&r, &a, &p);
        let chained = multiply(&r, &multiply(&a, &p));
        assert_eq!(fused.indptr().raw_storage(), chained.indptr().raw_storage());
        assert_eq!(fused.indices(), chained.indices());
        assert_eq!(fused.data(), chained.data());
        let largest = chained.data().iter().fold(0.0f64, |m, z| m.max(z.norm()));
        assert!(largest > 0.1, "a product that vanished tests nothing");
        // Both against the product of the dense matrices.
        let dense = |m: &CsMatI<Complex, u32>| {
            let mut d = vec![vec![Complex::new(0.0, 0.0); m.cols()]; m.rows()];
            for (i, row) in m.outer_iterator().enumerate() {
                row.iter().for_each(|(j, &v)| d[i][j] = v);
            }
            d
        };
        let (dr, da, dp) = (dense(&r), dense(&a), dense(&p));
        let df = dense(&fused);
        for (i, row) in df.iter().enumerate() {
            for (j, &got) in row.iter().enumerate() {
                let expected: Complex =
                    (0..60).flat_map(|k| (0..60).map(move |l| (k, l))).map(|(k, l)| dr[i][k] * da[k][l] * dp[l][j]).sum();
                // Measured: at most 1.6e-16 relative to the largest entry.
                assert!((got - expected).norm() <= 4e-16 * largest, "({i}, {j}): {got} against {expected}");
            }
        }
    }
}
