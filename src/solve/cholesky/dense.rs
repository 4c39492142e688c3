//! Dense kernels of the supernodal factorization: the lower triangle of a
//! product A Aᵀ of a column-major panel, and the Cholesky factorization of a
//! column-major trapezoid (its diagonal block and the rows below).

/// Columns factored together before the rest of the trapezoid is updated.
const PANEL: usize = 32;

/// A column-major panel: entry (i, k) at `values[k * ld + offset + i]`, i in 0..rows, k in 0..width.
#[derive(Clone, Copy)]
pub struct Panel<'a> {
    pub values: &'a [f64],
    pub ld: usize,
    pub offset: usize,
    pub rows: usize,
    pub width: usize,
}

/// Rows of C computed together (two two-lane SIMD registers) and columns (broadcasts).
const TILE: usize = 4;

/// Calls `out(i, j, Σ_k a(i, k) a(j, k))` for every i in 0..rows and j in
/// 0..columns with j ≤ i: the lower triangle of the first `columns` columns
/// of A Aᵀ. Tiles of 4 × 4: per k, four contiguous rows of A and four
/// broadcasts feed sixteen products that stay in registers.
#[inline]
pub fn lower_products(a: Panel, columns: usize, mut out: impl FnMut(usize, usize, f64)) {
    let column = |k: usize| &a.values[k * a.ld + a.offset..k * a.ld + a.offset + a.rows];
    let mut j = 0;
    while j < columns {
        let jw = TILE.min(columns - j);
        let mut i = j;
        while i < a.rows {
            let iw = TILE.min(a.rows - i);
            let mut c = [[0.0f64; TILE]; TILE];
            if iw == TILE && jw == TILE {
                for k in 0..a.width {
                    let col = column(k);
                    let x: [f64; TILE] = col[i..i + TILE].try_into().unwrap_or([0.0; TILE]);
                    let y: [f64; TILE] = col[j..j + TILE].try_into().unwrap_or([0.0; TILE]);
                    for q in 0..TILE {
                        for r in 0..TILE {
                            c[q][r] += x[r] * y[q];
                        }
                    }
                }
            } else {
                for k in 0..a.width {
                    let col = column(k);
                    for q in 0..jw {
                        for r in 0..iw {
                            c[q][r] += col[i + r] * col[j + q];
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
/// `columns` × `columns` the symmetric diagonal block, lower triangle read):
/// L₁₁ L₁₁ᵀ on top, L₂₁ = B L₁₁⁻ᵀ below, in panels of [`PANEL`] columns.
/// On a pivot that is not positive (relative to `diagonal`, the matrix's own
/// diagonal entry), returns its column and value.
pub fn factor_trapezoid(block: &mut [f64], rows: usize, columns: usize, diagonal: impl Fn(usize) -> f64) -> Result<(), (usize, f64)> {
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
                if ljk != 0.0 {
                    let (done, rest) = block.split_at_mut(j * rows);
                    let source = &done[k * rows + j..(k + 1) * rows];
                    for (t, s) in rest[j..rows].iter_mut().zip(source) {
                        *t -= ljk * s;
                    }
                }
            }
            let d = block[j * rows + j];
            if !(d > 1e-14 * diagonal(j).abs()) || !d.is_finite() {
                return Err((j, d));
            }
            let root = d.sqrt();
            block[j * rows + j] = root;
            let inverse = 1.0 / root;
            for v in &mut block[j * rows + j + 1..(j + 1) * rows] {
                *v *= inverse;
            }
        }
        p0 = p1;
    }
    Ok(())
}
