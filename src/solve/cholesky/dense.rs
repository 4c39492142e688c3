//! Dense kernels of the supernodal factorization: the lower triangle of a
//! product A Aᴴ of a column-major panel, and the Cholesky factorization of a
//! column-major trapezoid (its diagonal block and the rows below), over real
//! or complex entries (for reals Aᴴ = Aᵀ and the conjugations vanish).
//!
//! Nearly all of a factorization's multiply-adds are in the 4 × 4 tiles of
//! [`lower_products`]. In WebAssembly the real and complex tiles are written
//! with its SIMD instructions ([`Tile`]): the compiler does not find that
//! form of the loop by itself. The native build runs the plain loop.

use crate::sparse::{Complex, Scalar};

/// Columns factored together before the rest of the trapezoid is updated.
const PANEL: usize = 32;

/// A column-major panel: entry (i, k) at `values[k * ld + offset + i]`, i in 0..rows, k in 0..width.
#[derive(Clone, Copy)]
pub struct Panel<'a, T> {
    pub values: &'a [T],
    pub ld: usize,
    pub offset: usize,
    pub rows: usize,
    pub width: usize,
}

/// Rows of C computed together (two two-lane SIMD registers) and columns (broadcasts).
const TILE: usize = 4;

#[cfg(target_arch = "wasm32")]
impl<T> Panel<'_, T> {
    /// Whether rows i..i + 4 and j..j + 4 lie in the panel and every column's
    /// entries at those rows in `values`: the last read, column width − 1's
    /// entry max(i, j) + 3, is before (width − 1) ld + offset + max(i, j) + 4.
    fn holds_tile(&self, i: usize, j: usize) -> bool {
        let end = self.width.saturating_sub(1) * self.ld + self.offset + i.max(j) + TILE;
        self.width > 0 && i + TILE <= self.rows && j + TILE <= self.rows && end <= self.values.len()
    }
}

/// Entries with a 4 × 4 tile product: c[q][r] = Σ_k a(i + r, k) conj(a(j + q, k)).
pub trait Tile: Scalar {
    /// The tile of rows i..i + 4 against rows j..j + 4 of `a`, both within `a.rows`.
    fn tile(a: &Panel<Self>, i: usize, j: usize) -> [[Self; TILE]; TILE] {
        generic_tile(a, i, j)
    }
}

/// [`Tile::tile`] in plain arithmetic.
fn generic_tile<T: Scalar>(a: &Panel<T>, i: usize, j: usize) -> [[T; TILE]; TILE] {
    let mut c = [[T::default(); TILE]; TILE];
    for k in 0..a.width {
        let col = &a.values[k * a.ld + a.offset..k * a.ld + a.offset + a.rows];
        let x: [T; TILE] = col[i..i + TILE].try_into().unwrap_or([T::default(); TILE]);
        let y: [T; TILE] = col[j..j + TILE].try_into().unwrap_or([T::default(); TILE]);
        for q in 0..TILE {
            let yq = y[q].conj();
            for r in 0..TILE {
                c[q][r] += x[r] * yq;
            }
        }
    }
    c
}

impl Tile for Complex {
    /// Four 2 × 2 sub-tiles, each with eight two-lane accumulators: with x =
    /// (re, im) and y = a + ib, x conj(y) = a x + b (x_im, −x_re), so the
    /// sums of a x and of b swap(x) are kept apart and combined at the end.
    #[cfg(target_arch = "wasm32")]
    fn tile(a: &Panel<Complex>, i: usize, j: usize) -> [[Complex; TILE]; TILE] {
        use core::arch::wasm32::{
            f64x2_add, f64x2_extract_lane, f64x2_mul, f64x2_splat, i64x2_shuffle, v128, v128_load, v128_load64_splat,
        };
        if !a.holds_tile(i, j) {
            return generic_tile(a, i, j);
        }
        let mut c = [[Complex::default(); TILE]; TILE];
        let base = a.values.as_ptr();
        for (q0, r0) in [(0, 0), (0, 2), (2, 0), (2, 2)] {
            let (mut direct, mut swapped) = ([f64x2_splat(0.0); 4], [f64x2_splat(0.0); 4]);
            for k in 0..a.width {
                // SAFETY: the reads of column k lie in `values` (`holds_tile`); a
                // Complex is two f64 (re, im), as one v128 holds them.
                unsafe {
                    let col = base.add(k * a.ld + a.offset);
                    let x = [v128_load(col.add(i + r0) as *const v128), v128_load(col.add(i + r0 + 1) as *const v128)];
                    let sx = [i64x2_shuffle::<1, 0>(x[0], x[0]), i64x2_shuffle::<1, 0>(x[1], x[1])];
                    for q in 0..2 {
                        let y = col.add(j + q0 + q) as *const u64;
                        let (re, im) = (v128_load64_splat(y), v128_load64_splat(y.add(1)));
                        for r in 0..2 {
                            direct[2 * q + r] = f64x2_add(direct[2 * q + r], f64x2_mul(x[r], re));
                            swapped[2 * q + r] = f64x2_add(swapped[2 * q + r], f64x2_mul(sx[r], im));
                        }
                    }
                }
            }
            for q in 0..2 {
                for r in 0..2 {
                    let (d, s) = (direct[2 * q + r], swapped[2 * q + r]);
                    c[q0 + q][r0 + r] = Complex::new(
                        f64x2_extract_lane::<0>(d) + f64x2_extract_lane::<0>(s),
                        f64x2_extract_lane::<1>(d) - f64x2_extract_lane::<1>(s),
                    );
                }
            }
        }
        c
    }
}

impl Tile for f64 {
    /// Eight two-lane accumulators; per column two loads of x and four
    /// broadcasts of y feed eight multiplies and eight adds.
    #[cfg(target_arch = "wasm32")]
    fn tile(a: &Panel<f64>, i: usize, j: usize) -> [[f64; TILE]; TILE] {
        use core::arch::wasm32::{f64x2_add, f64x2_extract_lane, f64x2_mul, f64x2_splat, v128, v128_load, v128_load64_splat};
        let mut c = [[0.0; TILE]; TILE];
        if !a.holds_tile(i, j) {
            return generic_tile(a, i, j);
        }
        let mut acc = [f64x2_splat(0.0); 2 * TILE];
        let base = a.values.as_ptr();
        for k in 0..a.width {
            // SAFETY: the reads of column k lie in `values` (`holds_tile`).
            unsafe {
                let col = base.add(k * a.ld + a.offset);
                let x0 = v128_load(col.add(i) as *const v128);
                let x1 = v128_load(col.add(i + 2) as *const v128);
                for q in 0..TILE {
                    let yq = v128_load64_splat(col.add(j + q) as *const u64);
                    acc[2 * q] = f64x2_add(acc[2 * q], f64x2_mul(x0, yq));
                    acc[2 * q + 1] = f64x2_add(acc[2 * q + 1], f64x2_mul(x1, yq));
                }
            }
        }
        for (q, row) in c.iter_mut().enumerate() {
            *row = [
                f64x2_extract_lane::<0>(acc[2 * q]),
                f64x2_extract_lane::<1>(acc[2 * q]),
                f64x2_extract_lane::<0>(acc[2 * q + 1]),
                f64x2_extract_lane::<1>(acc[2 * q + 1]),
            ];
        }
        c
    }
}

/// Subtracts Σ_k a(i, k) conj(a(j, k)) from `dest[column(j) + row(i)]` for
/// every i in 0..rows and j in 0..columns with j ≤ i: the lower triangle of
/// the first `columns` columns of A Aᴴ, scattered. Tiles of 4 × 4: per k,
/// four contiguous rows of A and four broadcasts feed sixteen products that
/// stay in registers, and a tile looks up its four rows and four columns once.
#[inline]
pub fn lower_products<T: Tile>(
    a: Panel<T>,
    columns: usize,
    dest: &mut [T],
    row: impl Fn(usize) -> usize,
    column_of: impl Fn(usize) -> usize,
) {
    let column = |k: usize| &a.values[k * a.ld + a.offset..k * a.ld + a.offset + a.rows];
    let mut j = 0;
    while j < columns {
        let jw = TILE.min(columns - j);
        let targets: [usize; TILE] = std::array::from_fn(|q| if q < jw { column_of(j + q) } else { 0 });
        let mut i = j;
        while i < a.rows {
            let iw = TILE.min(a.rows - i);
            let rows: [usize; TILE] = std::array::from_fn(|r| if r < iw { row(i + r) } else { 0 });
            let mut c = [[T::default(); TILE]; TILE];
            if iw == TILE && jw == TILE {
                c = T::tile(&a, i, j);
            } else {
                for k in 0..a.width {
                    let col = column(k);
                    for q in 0..jw {
                        let yq = col[j + q].conj();
                        for r in 0..iw {
                            c[q][r] += col[i + r] * yq;
                        }
                    }
                }
            }
            for (q, column) in c.iter().enumerate().take(jw) {
                // Rows i + r ≥ j + q: the lower triangle.
                let first = (j + q).saturating_sub(i);
                for (r, &value) in column.iter().enumerate().take(iw).skip(first) {
                    dest[targets[q] + rows[r]] -= value;
                }
            }
            i += TILE;
        }
        j += jw;
    }
}

/// Factors the column-major trapezoid `block` (`rows` × `columns`, its top
/// `columns` × `columns` the Hermitian diagonal block, lower triangle read):
/// L₁₁ L₁₁ᴴ on top, L₂₁ = B L₁₁⁻ᴴ below, in panels of [`PANEL`] columns.
/// On a pivot that is not positive (relative to `diagonal`, the real part of
/// the matrix's own diagonal entry), returns its column and value.
pub fn factor_trapezoid<T: Tile>(
    block: &mut [T],
    rows: usize,
    columns: usize,
    diagonal: impl Fn(usize) -> f64,
) -> Result<(), (usize, f64)> {
    let mut p0 = 0;
    while p0 < columns {
        let p1 = (p0 + PANEL).min(columns);
        if p0 > 0 {
            // Rows p0.. of columns p0..p1 less the products with the factored columns 0..p0.
            let (done, rest) = block.split_at_mut(p0 * rows);
            let factored = Panel { values: done, ld: rows, offset: p0, rows: rows - p0, width: p0 };
            lower_products(factored, p1 - p0, rest, |i| p0 + i, |j| j * rows);
        }
        for j in p0..p1 {
            for k in p0..j {
                let ljk = block[k * rows + j];
                if ljk != T::default() {
                    let ljk = ljk.conj();
                    let (done, rest) = block.split_at_mut(j * rows);
                    let source = &done[k * rows + j..(k + 1) * rows];
                    for (t, &s) in rest[j..rows].iter_mut().zip(source) {
                        *t -= s * ljk;
                    }
                }
            }
            // The diagonal of a Hermitian matrix is real; so is every pivot.
            let d = block[j * rows + j].real();
            if !(d > 1e-14 * diagonal(j).abs()) || !d.is_finite() {
                return Err((j, d));
            }
            let root = d.sqrt();
            block[j * rows + j] = T::from_real(root);
            let inverse = 1.0 / root;
            for v in &mut block[j * rows + j + 1..(j + 1) * rows] {
                *v = *v * inverse;
            }
        }
        p0 = p1;
    }
    Ok(())
}
