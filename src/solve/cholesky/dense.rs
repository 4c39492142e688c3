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

/// The rows of a panel in groups of [`TILE`], each group's entries k-major:
/// (TILE g + r, k) at `packed[(g width + k) TILE + r]`, rows past the panel
/// zero. A tile then streams two contiguous runs instead of reading every
/// column at a stride of the supernode's height, and the panel's last
/// partial group needs no loop of its own.
fn pack<T: Scalar>(a: &Panel<T>, packed: &mut Vec<T>) {
    let groups = a.rows.div_ceil(TILE);
    packed.clear();
    if a.width == 0 {
        return;
    }
    packed.resize(groups * a.width * TILE, T::default());
    for (g, group) in packed.chunks_exact_mut(a.width * TILE).enumerate() {
        let first = g * TILE;
        let count = TILE.min(a.rows - first);
        for (k, entries) in group.chunks_exact_mut(TILE).enumerate() {
            let start = k * a.ld + a.offset + first;
            entries[..count].copy_from_slice(&a.values[start..start + count]);
        }
    }
}

/// Entries with a 4 × 4 tile product over packed groups ([`pack`]):
/// c[q][r] = Σ_k x(k, r) conj(y(k, q)), x and y the k-major runs of two
/// groups (`TILE` entries per k, the same length).
pub trait Tile: Scalar {
    /// The tile of the packed groups `x` (rows) and `y` (columns).
    fn tile(x: &[Self], y: &[Self]) -> [[Self; TILE]; TILE] {
        generic_tile(x, y)
    }
}

/// [`Tile::tile`] in plain arithmetic.
fn generic_tile<T: Scalar>(x: &[T], y: &[T]) -> [[T; TILE]; TILE] {
    let mut c = [[T::default(); TILE]; TILE];
    for (xk, yk) in x.chunks_exact(TILE).zip(y.chunks_exact(TILE)) {
        for q in 0..TILE {
            let yq = yk[q].conj();
            for r in 0..TILE {
                c[q][r] += xk[r] * yq;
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
    fn tile(x: &[Complex], y: &[Complex]) -> [[Complex; TILE]; TILE] {
        use core::arch::wasm32::{
            f64x2_add, f64x2_extract_lane, f64x2_mul, f64x2_splat, i64x2_shuffle, v128, v128_load, v128_load64_splat,
        };
        let steps = x.len().min(y.len()) / TILE;
        let mut c = [[Complex::default(); TILE]; TILE];
        let (xs, ys) = (x.as_ptr(), y.as_ptr());
        for (q0, r0) in [(0, 0), (0, 2), (2, 0), (2, 2)] {
            let (mut direct, mut swapped) = ([f64x2_splat(0.0); 4], [f64x2_splat(0.0); 4]);
            for k in 0..steps {
                // SAFETY: entries TILE k.. TILE k + 3 of both runs exist (k < steps); a
                // Complex is two f64 (re, im), as one v128 holds them.
                unsafe {
                    let xk = xs.add(TILE * k + r0);
                    let yk = ys.add(TILE * k + q0);
                    let xv = [v128_load(xk as *const v128), v128_load(xk.add(1) as *const v128)];
                    let sx = [i64x2_shuffle::<1, 0>(xv[0], xv[0]), i64x2_shuffle::<1, 0>(xv[1], xv[1])];
                    for q in 0..2 {
                        let yq = yk.add(q) as *const u64;
                        let (re, im) = (v128_load64_splat(yq), v128_load64_splat(yq.add(1)));
                        for r in 0..2 {
                            direct[2 * q + r] = f64x2_add(direct[2 * q + r], f64x2_mul(xv[r], re));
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
    /// Eight two-lane accumulators; per k two loads of x and four
    /// broadcasts of y feed eight multiplies and eight adds.
    #[cfg(target_arch = "wasm32")]
    fn tile(x: &[f64], y: &[f64]) -> [[f64; TILE]; TILE] {
        use core::arch::wasm32::{f64x2_add, f64x2_extract_lane, f64x2_mul, f64x2_splat, v128, v128_load, v128_load64_splat};
        let steps = x.len().min(y.len()) / TILE;
        let mut acc = [f64x2_splat(0.0); 2 * TILE];
        let (xs, ys) = (x.as_ptr(), y.as_ptr());
        for k in 0..steps {
            // SAFETY: entries TILE k..TILE k + 3 of both runs exist (k < steps).
            unsafe {
                let xk = xs.add(TILE * k);
                let yk = ys.add(TILE * k);
                let x0 = v128_load(xk as *const v128);
                let x1 = v128_load(xk.add(2) as *const v128);
                for q in 0..TILE {
                    let yq = v128_load64_splat(yk.add(q) as *const u64);
                    acc[2 * q] = f64x2_add(acc[2 * q], f64x2_mul(x0, yq));
                    acc[2 * q + 1] = f64x2_add(acc[2 * q + 1], f64x2_mul(x1, yq));
                }
            }
        }
        let mut c = [[0.0; TILE]; TILE];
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
/// the first `columns` columns of A Aᴴ, scattered. Tiles of 4 × 4 over A's
/// rows packed into `packed` ([`pack`]): per k, four rows of A and four
/// broadcasts feed sixteen products that stay in registers, and a tile
/// looks up its four rows and four columns once.
#[inline]
pub fn lower_products<T: Tile>(
    a: Panel<T>,
    columns: usize,
    dest: &mut [T],
    row: impl Fn(usize) -> usize,
    column_of: impl Fn(usize) -> usize,
    packed: &mut Vec<T>,
) {
    pack(&a, packed);
    let run = a.width * TILE;
    let group = |i: usize| &packed[i / TILE * run..(i / TILE + 1) * run];
    // j steps by TILE, so every tile starts a group.
    let mut j = 0;
    while j < columns {
        let jw = TILE.min(columns - j);
        let targets: [usize; TILE] = std::array::from_fn(|q| if q < jw { column_of(j + q) } else { 0 });
        let mut i = j;
        while i < a.rows {
            let iw = TILE.min(a.rows - i);
            let rows: [usize; TILE] = std::array::from_fn(|r| if r < iw { row(i + r) } else { 0 });
            let c = T::tile(group(i), group(j));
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
    packed: &mut Vec<T>,
) -> Result<(), (usize, f64)> {
    let mut p0 = 0;
    while p0 < columns {
        let p1 = (p0 + PANEL).min(columns);
        if p0 > 0 {
            // Rows p0.. of columns p0..p1 less the products with the factored columns 0..p0.
            let (done, rest) = block.split_at_mut(p0 * rows);
            let factored = Panel { values: done, ld: rows, offset: p0, rows: rows - p0, width: p0 };
            lower_products(factored, p1 - p0, rest, |i| p0 + i, |j| j * rows, packed);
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
