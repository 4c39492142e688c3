//! Dense Cholesky factorization and solves of small Hermitian matrices,
//! row-major with the lower factor in place (the coarsest level, block
//! smoothing).

use crate::sparse::Scalar;

/// A = L Lᴴ of the m × m Hermitian `a` (row-major, lower triangle read),
/// L written over the lower triangle; the strict upper triangle is left as
/// it was. Returns the first column whose pivot is not positive.
pub(super) fn factor_in_place<T: Scalar>(a: &mut [T], m: usize) -> Result<(), usize> {
    for j in 0..m {
        let row_j = &a[j * m..j * m + j];
        let d = a[j * m + j].real() - T::dot_conj(row_j, row_j).real();
        if !(d > 0.0 && d.is_finite()) {
            return Err(j);
        }
        let d = d.sqrt();
        a[j * m + j] = T::from_real(d);
        for i in j + 1..m {
            let (above, below) = a.split_at_mut(i * m);
            let s = below[j] - T::dot_conj(&below[..j], &above[j * m..j * m + j]);
            below[j] = s * (1.0 / d);
        }
    }
    Ok(())
}

/// x ← (L Lᴴ)⁻¹ x for the row-major lower factor `l` of [`factor_in_place`].
pub(super) fn solve_in_place<T: Scalar>(l: &[T], x: &mut [T]) {
    let m = x.len();
    for i in 0..m {
        let mut s = x[i];
        for k in 0..i {
            s -= l[i * m + k] * x[k];
        }
        x[i] = s * (1.0 / l[i * m + i].real());
    }
    for i in (0..m).rev() {
        let mut s = x[i];
        for k in i + 1..m {
            s -= l[k * m + i].conj() * x[k];
        }
        x[i] = s * (1.0 / l[i * m + i].real());
    }
}
