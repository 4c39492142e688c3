//! The structural conversions the solvers rely on, against dense references:
//! the complex form of 2×2-block matrices and the exact Hermitian test.

mod common;

use common::Rng;
use polyddg::sparse::{adjoint, complex_form, is_hermitian, Complex, ComplexCsr, Csr};
use sprs::TriMatI;

/// A random real 2n×2n matrix with a sparse, irregular pattern: blocks with
/// one to four stored entries, rows of a node that hold different columns.
fn random_block_matrix(rng: &mut Rng, nodes: usize) -> Csr {
    let mut t = TriMatI::<f64, u32>::new((2 * nodes, 2 * nodes));
    for i in 0..2 * nodes {
        for _ in 0..1 + rng.index(6) {
            t.add_triplet(i, rng.index(2 * nodes), rng.range(-1.0, 1.0));
        }
    }
    t.to_csr()
}

#[test]
fn the_complex_form_projects_every_block_as_a_dense_reference_does() {
    let mut rng = Rng::new(7);
    for nodes in [1, 2, 5, 40] {
        let a = random_block_matrix(&mut rng, nodes);
        let dense = a.to_dense();
        let (complex, defect) = complex_form(&a);
        let largest = dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut expected_defect = 0.0f64;
        for i in 0..nodes {
            for j in 0..nodes {
                let b = |r: usize, c: usize| dense[[2 * i + r, 2 * j + c]];
                let expected = Complex::new(0.5 * (b(0, 0) + b(1, 1)), 0.5 * (b(1, 0) - b(0, 1)));
                expected_defect = expected_defect.max(0.5 * (b(0, 0) - b(1, 1)).abs()).max(0.5 * (b(1, 0) + b(0, 1)).abs());
                let stored = complex.get(i, j);
                let any = (0..2).any(|r| (0..2).any(|c| a.get(2 * i + r, 2 * j + c).is_some()));
                // A block is stored exactly when one of its four entries is.
                assert_eq!(stored.is_some(), any, "block ({i}, {j}) of {nodes} nodes");
                assert_eq!(stored.copied().unwrap_or_default(), expected, "block ({i}, {j}) of {nodes} nodes");
            }
        }
        assert_eq!(defect, expected_defect / largest);
    }
}

/// A random Hermitian matrix with a symmetric pattern, explicit zeros included.
fn random_hermitian(rng: &mut Rng, n: usize) -> ComplexCsr {
    let mut t = TriMatI::<Complex, u32>::new((n, n));
    for i in 0..n {
        t.add_triplet(i, i, Complex::new(rng.range(1.0, 2.0), 0.0));
        for _ in 0..rng.index(4) {
            let j = rng.index(n);
            if j != i && t.find_locations(i, j).is_empty() {
                let z = if rng.uniform() < 0.2 { Complex::default() } else { Complex::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) };
                t.add_triplet(i, j, z);
                t.add_triplet(j, i, z.conj());
            }
        }
    }
    t.to_csr()
}

#[test]
fn the_hermitian_test_agrees_with_the_conjugate_transpose() {
    let mut rng = Rng::new(11);
    let reference = |a: &ComplexCsr| adjoint(a) == *a;
    for n in [1, 2, 6, 50] {
        let a = random_hermitian(&mut rng, n);
        assert!(is_hermitian(&a) && reference(&a));
        let off: Vec<(usize, usize)> = a.iter().map(|(_, (i, j))| (i as usize, j as usize)).filter(|&(i, j)| i != j).collect();
        for &(i, j) in off.iter().take(8) {
            // One entry changed on one side only.
            let mut changed = a.clone();
            *changed.get_mut(i, j).unwrap() += Complex::new(0.0, 1e-12);
            assert!(!is_hermitian(&changed) && !reference(&changed), "({i}, {j}) changed");
            // One entry dropped from one side only (the pattern no longer symmetric).
            let mut t = TriMatI::<Complex, u32>::new((n, n));
            for (v, (r, c)) in a.iter() {
                if (r as usize, c as usize) != (i, j) {
                    t.add_triplet(r as usize, c as usize, *v);
                }
            }
            let dropped: ComplexCsr = t.to_csr();
            assert!(!is_hermitian(&dropped) && !reference(&dropped), "({i}, {j}) dropped");
        }
        // A diagonal entry that is not real.
        let mut diagonal = a.clone();
        *diagonal.get_mut(n - 1, n - 1).unwrap() += Complex::new(0.0, 1e-12);
        assert!(!is_hermitian(&diagonal));
    }
    // Not square.
    let wide: ComplexCsr = TriMatI::<Complex, u32>::new((2, 3)).to_csr();
    assert!(!is_hermitian(&wide));
}

/// A random matrix whose pattern and values are symmetric except for a few
/// one-sided entries (left or right of the diagonal) and changed values.
fn nearly_symmetric(rng: &mut Rng, n: usize, defects: usize) -> Csr {
    let mut entries = std::collections::BTreeMap::new();
    for i in 0..n {
        entries.insert((i, i), rng.range(1.0, 2.0));
        for _ in 0..rng.index(4) {
            let j = rng.index(n);
            if j != i {
                let v = rng.range(-1.0, 1.0);
                entries.insert((i, j), v);
                entries.insert((j, i), v);
            }
        }
    }
    for _ in 0..defects {
        let (i, j) = (rng.index(n), rng.index(n));
        match rng.index(3) {
            0 => {
                entries.remove(&(i, j));
            }
            1 => {
                entries.insert((i, j), rng.range(-1.0, 1.0));
            }
            _ => {
                entries.entry((i, j)).and_modify(|v| *v *= 1.0 + 1e-9);
            }
        }
    }
    let mut t = TriMatI::<f64, u32>::new((n, n));
    for (&(i, j), &v) in &entries {
        t.add_triplet(i, j, v);
    }
    t.to_csr()
}

#[test]
fn the_one_pass_symmetry_tests_agree_with_the_dense_transpose() {
    use polyddg::sparse::{asymmetry, first_asymmetry};
    let mut rng = Rng::new(5);
    let (mut symmetric, mut asymmetric) = (0, 0);
    for case in 0..400 {
        let n = 1 + case % 30;
        let a = nearly_symmetric(&mut rng, n, case % 4);
        let dense = a.to_dense();
        let mut largest = 0.0f64;
        let mut first = None;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (dense[[i, j]], dense[[j, i]]);
                largest = largest.max((x - y).abs());
                // Row order of the pairs (i, j) with i < j, as the merge reports them.
                if i < j && first.is_none() && (x - y).abs() > 1e-12 * x.abs().max(y.abs()) {
                    first = Some((i, j, x, y));
                }
            }
        }
        assert_eq!(asymmetry(&a), largest, "case {case}");
        let found = first_asymmetry(&a, 1e-12);
        assert_eq!(found.is_some(), first.is_some(), "case {case}: {found:?} against {first:?}");
        if found.is_some() {
            asymmetric += 1;
        } else {
            symmetric += 1;
        }
    }
    // Both kinds occur often enough to matter.
    assert!(symmetric > 100 && asymmetric > 100, "{symmetric} symmetric, {asymmetric} not");
}

#[test]
fn the_real_form_writes_every_complex_entry_as_its_block() {
    let mut rng = Rng::new(5);
    for n in [1, 3, 40] {
        let z = random_hermitian(&mut rng, n);
        let real = polyddg::sparse::real_form(&z);
        assert_eq!((real.rows(), real.cols(), real.nnz()), (2 * n, 2 * n, 4 * z.nnz()));
        for (v, (i, j)) in z.iter() {
            let (i, j) = (i as usize, j as usize);
            let block = [[v.re, -v.im], [v.im, v.re]];
            for (r, row) in block.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    assert_eq!(real.get(2 * i + r, 2 * j + c), Some(&x), "entry ({i}, {j}), block ({r}, {c})");
                }
            }
        }
        // And the complex form reads it back exactly.
        assert_eq!(complex_form(&real), (z, 0.0));
    }
}

#[test]
fn the_whole_hermitian_matrix_comes_back_from_its_lower_triangle() {
    let mut rng = Rng::new(13);
    for n in [1, 2, 9, 60] {
        let a = random_hermitian(&mut rng, n);
        let lower = polyddg::sparse::lower_triangle(&a);
        assert!(lower.nnz() < a.nnz() || n == 1);
        assert_eq!(polyddg::sparse::hermitian_from_lower(&lower), a, "{n} rows");
    }
}
