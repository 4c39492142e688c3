//! Dense kernels of the supernodal factorization: the lower triangle of a
//! product A Aᴴ of a column-major panel, and the Cholesky factorization of a
//! column-major trapezoid (its diagonal block and the rows below), over real
//! or complex entries (for reals Aᴴ = Aᵀ and the conjugations vanish).

use crate::sparse::Scalar;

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

/// Calls `out(i, j, Σ_k a(i, k) conj(a(j, k)))` for every i in 0..rows and
/// j in 0..columns with j ≤ i: the lower triangle of the first `columns`
/// columns of A Aᴴ. Tiles of 4 × 4: per k, four contiguous rows of A and four
/// broadcasts feed sixteen products that stay in registers.
#[inline]
pub fn lower_products<T: Scalar>(a: Panel<T>, columns: usize, mut out: impl FnMut(usize, usize, T)) {
    let column = |k: usize| &a.values[k * a.ld + a.offset..k * a.ld + a.offset + a.rows];
    let mut j = 0;
    while j < columns {
        let jw = TILE.min(columns - j);
        let mut i = j;
        while i < a.rows {
            let iw = TILE.min(a.rows - i);
            let mut c = [[T::default(); TILE]; TILE];
            if iw == TILE && jw == TILE {
                for k in 0..a.width {
                    let col = column(k);
                    let x: [T; TILE] = col[i..i + TILE].try_into().unwrap_or([T::default(); TILE]);
                    let y: [T; TILE] = col[j..j + TILE].try_into().unwrap_or([T::default(); TILE]);
                    for q in 0..TILE {
                        let yq = y[q].conj();
                        for r in 0..TILE {
                            c[q][r] += x[r] * yq;
                        }
                    }
                }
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
                for (r, &value) in column.iter().enumerate().take(iw) {
                    if i + r >= j + q {
                        out(i + r, j + q, value);
                    }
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
pub fn factor_trapezoid<T: Scalar>(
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
            lower_products(factored, p1 - p0, |i, j, v| rest[j * rows + p0 + i] -= v);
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
