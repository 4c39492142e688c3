//! The sparse Cholesky factorization: exact solves on mesh matrices (with a
//! fill far below the natural order's), the complex factor of real forms of
//! Hermitian matrices, refactorization on one pattern, and clear errors for
//! what it cannot factor.

mod common;

use common::relative_residual;
use polyddg::error::SolveError;
use polyddg::solve::{ordering::nested_dissection, SparseCholesky};
use polyddg::sparse::{csr_from_raw, diagonal, Csr};
use polyddg::vector::{vector_laplacian, Connection};
use polyddg::{dec, generate, PolyMesh};

/// M + t L of a mesh: symmetric positive definite, the heat method's matrix.
fn heat(mesh: &PolyMesh, t: f64) -> Csr {
    &diagonal(&dec::vertex_areas(mesh)) + &(&dec::laplacian(mesh, 1.0).unwrap() * t)
}

fn rhs(n: usize) -> Vec<f64> {
    (0..n).map(|i| ((i * 37) % 101) as f64 / 50.0 - 1.0).collect()
}

#[test]
fn solves_mesh_systems_to_rounding() {
    for (name, mesh) in [
        ("quad sphere", generate::cube_sphere(24)),
        ("hexagon torus", generate::torus(1.0, 0.4, 40, 20, generate::TorusTiling::Hexagons)),
        ("concave zigzag grid", generate::grid_zigzag(30, 30, 0.25)),
    ] {
        let a = heat(&mesh, 0.01);
        let factor = SparseCholesky::new(&a).unwrap();
        let b = rhs(a.rows());
        let x = factor.solve(&b).unwrap();
        let residual = relative_residual(&a, &x, &b);
        println!("{name}: n = {}, nnz(L) = {}, residual {residual:.1e}", a.rows(), factor.factor_nnz());
        assert!(residual < 1e-13, "{name}: residual {residual}");
    }
}

/// Fill of L for the natural order (the pattern's own), by the row-pattern count.
fn natural_fill(a: &Csr) -> usize {
    // Symbolic Cholesky in the natural order via the elimination tree.
    let n = a.rows();
    let mut parent = vec![usize::MAX; n];
    let mut ancestor = vec![usize::MAX; n];
    let mut count = n;
    let mut flag = vec![usize::MAX; n];
    for k in 0..n {
        for (j, _) in a.outer_view(k).unwrap().iter() {
            let mut i = j;
            while i != usize::MAX && i < k {
                let next = ancestor[i];
                ancestor[i] = k;
                if next == usize::MAX {
                    parent[i] = k;
                }
                i = next;
            }
        }
        flag[k] = k;
        for (j, _) in a.outer_view(k).unwrap().iter() {
            let mut i = j;
            while i < k && flag[i] != k {
                flag[i] = k;
                count += 1;
                i = parent[i];
            }
        }
    }
    count
}

#[test]
fn nested_dissection_keeps_the_fill_low() {
    // Per-row fill: natural (banded) order grows like √n, nested dissection like log n.
    let mut per_row = Vec::new();
    for k in [40, 80] {
        let a = heat(&generate::grid_quads(k, k), 0.01);
        let n = a.rows();
        let ours = SparseCholesky::new(&a).unwrap().factor_nnz();
        let natural = natural_fill(&a);
        println!(
            "{k}×{k} grid (n = {n}): nnz(L) per row: nested dissection {:.1}, natural order {:.1}",
            ours as f64 / n as f64,
            natural as f64 / n as f64
        );
        per_row.push((ours as f64 / n as f64, natural as f64 / n as f64));
        // The ordering is a permutation.
        let mut perm = nested_dissection(&a);
        perm.sort_unstable();
        assert!(perm.iter().enumerate().all(|(i, &p)| p as usize == i));
    }
    let (small, large) = (per_row[0], per_row[1]);
    assert!(large.0 < 0.6 * large.1, "80×80: nested dissection {} vs natural {} per row", large.0, large.1);
    assert!(large.0 / small.0 < 1.4, "nested dissection's fill per row grew {}× from 40×40 to 80×80", large.0 / small.0);
}

#[test]
fn refactoring_new_values_on_one_pattern() {
    let mesh = generate::cube_sphere(12);
    let mut factor = SparseCholesky::new(&heat(&mesh, 0.01)).unwrap();
    for t in [0.1, 1.0, 10.0] {
        let a = heat(&mesh, t);
        factor.refactor(&a).unwrap();
        let b = rhs(a.rows());
        let residual = relative_residual(&a, &factor.solve(&b).unwrap(), &b);
        assert!(residual < 1e-12, "t = {t}: residual {residual}");
    }
    let other = heat(&generate::cube_sphere(8), 0.01);
    assert!(matches!(factor.refactor(&other), Err(SolveError::DimensionMismatch(_))));
    // Same size and row lengths, other columns: couplings (0, 1), (2, 3) against (0, 2), (1, 3).
    let coupled = |pairs: [(u32, u32); 2]| {
        let mut rows = vec![Vec::new(); 4];
        for (i, j) in pairs {
            rows[i as usize].push((j, -1.0));
            rows[j as usize].push((i, -1.0));
        }
        let (mut indptr, mut indices, mut values) = (vec![0u32], Vec::new(), Vec::new());
        for (i, mut row) in rows.into_iter().enumerate() {
            row.push((i as u32, 4.0));
            row.sort_by_key(|&(j, _)| j);
            indices.extend(row.iter().map(|&(j, _)| j));
            values.extend(row.iter().map(|&(_, v)| v));
            indptr.push(indices.len() as u32);
        }
        csr_from_raw((4, 4), indptr, indices, values).unwrap()
    };
    let mut small = SparseCholesky::new(&coupled([(0, 1), (2, 3)])).unwrap();
    assert!(matches!(small.refactor(&coupled([(0, 2), (1, 3)])), Err(SolveError::DimensionMismatch(_))));
    // A refactorization that fails at a pivot leaves a factor that still
    // answers (with values of no use) and factors the next matrix exactly.
    let a = heat(&mesh, 1.0);
    assert!(matches!(factor.refactor(&(&a * -1.0)), Err(SolveError::Factorization { .. })));
    assert_eq!(factor.solve(&rhs(a.rows())).unwrap().len(), a.rows());
    factor.refactor(&a).unwrap();
    let b = rhs(a.rows());
    let residual = relative_residual(&a, &factor.solve(&b).unwrap(), &b);
    assert!(residual < 1e-12, "after a failed refactorization: residual {residual}");
}

/// A second factor on the first one's analysis: each solves its own matrix,
/// and a matrix of another pattern is refused.
#[test]
fn a_factor_made_on_another_factors_analysis_solves_its_own_matrix() {
    let mesh = generate::cube_sphere(12);
    let (a, b) = (heat(&mesh, 0.01), heat(&mesh, 10.0));
    let first = SparseCholesky::new(&a).unwrap();
    let second = first.refactored(&b).unwrap();
    let rhs = rhs(a.rows());
    for (name, factor, matrix) in [("first", &first, &a), ("second", &second, &b)] {
        let residual = relative_residual(matrix, &factor.solve(&rhs).unwrap(), &rhs);
        assert!(residual < 1e-12, "{name}: residual {residual}");
    }
    // The two matrices differ enough that either factor fails the other's system.
    let crossed = relative_residual(&b, &first.solve(&rhs).unwrap(), &rhs);
    assert!(crossed > 1e-3, "crossed residual {crossed}");
    let other = heat(&generate::cube_sphere(8), 0.01);
    assert!(matches!(first.refactored(&other), Err(SolveError::DimensionMismatch(_))));
}

#[test]
fn what_cannot_be_factored_is_named() {
    // The Laplacian of a closed mesh is singular: the last pivot vanishes.
    let l = dec::laplacian(&generate::cube_sphere(6), 1.0).unwrap();
    let e = SparseCholesky::new(&l).unwrap_err();
    assert!(matches!(e, SolveError::Factorization { .. }), "{e}");
    assert!(e.to_string().contains("not positive definite"), "{e}");
    // Indefinite: −(M + L).
    let a = heat(&generate::cube_sphere(6), 0.1);
    assert!(matches!(SparseCholesky::new(&(&a * -1.0)), Err(SolveError::Factorization { .. })));
    let factor = SparseCholesky::new(&a).unwrap();
    assert!(matches!(factor.solve(&[1.0; 3]), Err(SolveError::DimensionMismatch(_))));
    let mut b = vec![0.0; a.rows()];
    b[2] = f64::NAN;
    assert!(matches!(factor.solve(&b), Err(SolveError::NonFinite(_))));
    // The first column coupled to `row`.
    let neighbour = |row: usize| a.outer_view(row).unwrap().indices().iter().map(|&j| j as usize).find(|&j| j != row).unwrap();
    // One coupling changed in one triangle only: refused with its place,
    // since a factorization reads one triangle and would solve another
    // matrix; a rounding-level difference is accepted and solved.
    let column = neighbour(5);
    for (relative, refused) in [(1e-2, true), (1e-15, false)] {
        let mut skewed = a.clone();
        *skewed.get_mut(5, column).unwrap() *= 1.0 + relative;
        match SparseCholesky::new(&skewed) {
            Err(SolveError::NotSymmetric { row, col, .. }) => {
                assert!(refused, "{relative}");
                assert_eq!((row.min(col), row.max(col)), (5.min(column), 5.max(column)));
            }
            Ok(factor) => {
                assert!(!refused, "{relative}: factored a matrix that is not symmetric");
                let b = rhs(a.rows());
                assert!(relative_residual(&skewed, &factor.solve(&b).unwrap(), &b) < 1e-13);
            }
            Err(e) => panic!("{relative}: {e}"),
        }
    }
    // A NaN or infinite coupling (both triangles) is named as such, not as
    // a failed pivot, by a new factor and by a refactorization.
    for bad in [f64::NAN, f64::INFINITY] {
        let mut poisoned = a.clone();
        let (row, column) = (3, neighbour(3));
        *poisoned.get_mut(row, column).unwrap() = bad;
        *poisoned.get_mut(column, row).unwrap() = bad;
        assert!(matches!(SparseCholesky::new(&poisoned), Err(SolveError::NonFinite("matrix"))), "{bad}");
        assert!(matches!(factor.clone().refactor(&poisoned), Err(SolveError::NonFinite("matrix"))), "{bad}");
    }
}

/// A 2V×2V matrix of 2×2 blocks (a planar map's Hessian) is ordered by its
/// vertex graph: each vertex's two unknowns stay together, and the solve is exact.
#[test]
fn block_matrices_are_ordered_by_vertices() {
    let mesh = generate::grid_quads(30, 30);
    let a = heat(&mesh, 0.01);
    let n = a.rows();
    // A ⊗ [[2, 1], [1, 2]]: every entry becomes a full 2×2 block.
    let (mut indptr, mut indices, mut values) = (vec![0u32], Vec::new(), Vec::new());
    for i in 0..n {
        for r in 0..2 {
            for (j, &v) in a.outer_view(i).unwrap().iter() {
                for c in 0..2 {
                    indices.push((2 * j + c) as u32);
                    values.push(v * if r == c { 2.0 } else { 1.0 });
                }
            }
            indptr.push(indices.len() as u32);
        }
    }
    let blocks = polyddg::sparse::csr_from_raw((2 * n, 2 * n), indptr, indices, values).unwrap();
    let perm = nested_dissection(&blocks);
    assert!(perm.chunks_exact(2).all(|p| p[0] % 2 == 0 && p[1] == p[0] + 1), "a vertex's two unknowns are split");
    let factor = SparseCholesky::new(&blocks).unwrap();
    let b = rhs(2 * n);
    let residual = relative_residual(&blocks, &factor.solve(&b).unwrap(), &b);
    let scalar = SparseCholesky::new(&a).unwrap().factor_nnz();
    println!("blocks: nnz(L) {} (scalar matrix {scalar}), residual {residual:.1e}", factor.factor_nnz());
    assert!(residual < 1e-13, "residual {residual}");
    // Each scalar entry of L becomes at most a full block: ≤ 4× the scalar fill (plus the diagonal blocks' upper halves).
    assert!(factor.factor_nnz() <= 4 * scalar, "{} against {scalar}", factor.factor_nnz());
}

/// The couplings (i, j, weight) of an irregular pattern on 700 unknowns: a
/// dense block wider than one panel (the in-supernode update), a hub row
/// coupled to everything (one tall supernode updated by all), independent
/// pieces (a forest of elimination trees) and isolated diagonal entries.
fn irregular_couplings() -> (usize, Vec<(usize, usize, f64)>) {
    let mut couplings = Vec::new();
    // 0..120: a dense block (every pair coupled).
    for i in 0..120 {
        for j in i + 1..120 {
            couplings.push((i, j, 1.0 + ((i * 7 + j * 3) % 5) as f64));
        }
    }
    // 120..400: a random sparse graph with a hub at 120.
    let mut state = 12345u64;
    let mut random = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) as usize
    };
    for i in 121..400 {
        couplings.push((120, i, 0.5));
        for _ in 0..3 {
            let j = 121 + random() % 279;
            if j != i {
                couplings.push((i, j, 1.0 + (random() % 4) as f64 / 4.0));
            }
        }
    }
    // 400..690: a separate path, then 690..700 isolated.
    for i in 400..689 {
        couplings.push((i, i + 1, 2.0));
    }
    // Each pair once, and dyadic weights: every sum of the assembly is exact
    // in any order, so the complex form's two real copies stay identical.
    let mut seen = std::collections::HashSet::new();
    couplings.retain(|&(i, j, _)| seen.insert((i.min(j), i.max(j))));
    (700, couplings)
}

/// Irregular patterns reach every path of the supernodal factorization
/// ([`irregular_couplings`]): a graph Laplacian of them plus a small diagonal.
#[test]
fn irregular_patterns_factor_exactly() {
    let (n, couplings) = irregular_couplings();
    let mut tri = sprs::TriMatI::<f64, u32>::new((n, n));
    for (i, j, w) in couplings {
        tri.add_triplet(i, j, -w);
        tri.add_triplet(j, i, -w);
        tri.add_triplet(i, i, w);
        tri.add_triplet(j, j, w);
    }
    for i in 0..n {
        tri.add_triplet(i, i, 0.125 + (i % 3) as f64 * 0.0625);
    }
    let a: Csr = tri.to_csr();
    let factor = SparseCholesky::new(&a).unwrap();
    let b = rhs(n);
    let residual = relative_residual(&a, &factor.solve(&b).unwrap(), &b);
    println!("irregular: nnz(L) {}, residual {residual:.1e}", factor.factor_nnz());
    assert!(residual < 1e-12, "residual {residual}");
}

/// The same irregular pattern with a unit complex number on every coupling
/// (a connection Laplacian: −w e^{iφ} at (i, j), −w e^{−iφ} at (j, i)), in
/// real form: every supernodal path with complex entries.
#[test]
fn irregular_complex_patterns_factor_exactly() {
    let (n, couplings) = irregular_couplings();
    let mut tri = sprs::TriMatI::<f64, u32>::new((2 * n, 2 * n));
    // The block αI + βJ of α + iβ at node (i, j).
    let mut block = |i: usize, j: usize, re: f64, im: f64| {
        tri.add_triplet(2 * i, 2 * j, re);
        tri.add_triplet(2 * i, 2 * j + 1, -im);
        tri.add_triplet(2 * i + 1, 2 * j, im);
        tri.add_triplet(2 * i + 1, 2 * j + 1, re);
    };
    for (k, &(i, j, w)) in couplings.iter().enumerate() {
        let phi = 0.7 * k as f64;
        block(i, j, -w * phi.cos(), -w * phi.sin());
        block(j, i, -w * phi.cos(), w * phi.sin());
        block(i, i, w, 0.0);
        block(j, j, w, 0.0);
    }
    for i in 0..n {
        block(i, i, 0.125 + (i % 3) as f64 * 0.0625, 0.0);
    }
    let a: Csr = tri.to_csr();
    let factor = SparseCholesky::new(&a).unwrap();
    assert!(factor.is_complex());
    let b = rhs(2 * n);
    let residual = relative_residual(&a, &factor.solve(&b).unwrap(), &b);
    println!("irregular complex: nnz(L) {}, residual {residual:.1e}", factor.factor_nnz());
    assert!(residual < 1e-12, "residual {residual}");
}

/// The pieces nested dissection leaves unsplit are ordered by minimum degree
/// counting their separator neighbours: on Spot and a cube sphere that keeps
/// nnz(L) a fifth below a profile (reverse Cuthill–McKee) order of them.
#[test]
fn small_pieces_are_ordered_by_minimum_degree() {
    let spot =
        polyddg::read_obj(&std::fs::read_to_string(format!("{}/meshes/spot_quadrangulated.obj", env!("CARGO_MANIFEST_DIR"))).unwrap())
            .unwrap();
    // Measured nnz(L) per row: Spot 39.7, cube sphere 40 (9,602 vertices) 47.3 (reverse Cuthill–McKee leaves: 51.1, 60.0).
    for (name, mesh, measured) in [("Spot", spot, 39.7), ("cube sphere", generate::cube_sphere(40), 47.3)] {
        let a = heat(&mesh, 0.01);
        let per_row = SparseCholesky::new(&a).unwrap().factor_nnz() as f64 / a.rows() as f64;
        println!("{name}: nnz(L) per row {per_row:.1}");
        assert!(per_row < 1.08 * measured, "{name}: nnz(L) per row {per_row}");
    }
}

/// M + t L^∇ of a mesh (the vector heat operator, 4-direction fields): the
/// real form of a complex Hermitian matrix, with blocks αI + βJ, β ≠ 0.
fn vector_heat(mesh: &PolyMesh, t: f64) -> Csr {
    let connection = Connection::levi_civita(mesh).unwrap();
    let areas: Vec<f64> = dec::vertex_areas(mesh).iter().flat_map(|&a| [a, a]).collect();
    &diagonal(&areas) + &(&vector_laplacian(mesh, &connection, 1.0, 4).unwrap() * t)
}

/// `a` with entry (0, 0) changed by `delta` (a stored entry).
fn nudged(a: &Csr, delta: f64) -> Csr {
    let mut values = a.data().to_vec();
    values[a.outer_view(0).unwrap().iter().position(|(j, _)| j == 0).unwrap()] += delta;
    csr_from_raw(a.shape(), a.indptr().raw_storage().to_vec(), a.indices().to_vec(), values).unwrap()
}

/// The real form of a Hermitian matrix is factored as the complex matrix:
/// the same solution as the real factorization (to rounding), with about a
/// quarter of its stored entries. A matrix one rounding step away from that
/// form is factored as a real one.
#[test]
fn real_forms_of_hermitian_matrices_are_factored_as_complex_matrices() {
    for (name, mesh) in [
        ("quad sphere", generate::cube_sphere(16)),
        ("scan-like", generate::scan_like(&generate::cube_sphere(8))),
        ("hexagon torus", generate::torus(1.0, 0.4, 30, 15, generate::TorusTiling::Hexagons)),
    ] {
        let a = vector_heat(&mesh, 0.01);
        let complex = SparseCholesky::new(&a).unwrap();
        assert!(complex.is_complex(), "{name}");
        let b = rhs(a.rows());
        let x = complex.solve(&b).unwrap();
        let residual = relative_residual(&a, &x, &b);
        // A copy whose first diagonal entry is a rounding step larger has no exact complex form.
        let real_a = nudged(&a, a.outer_view(0).unwrap().get(0).unwrap() * f64::EPSILON);
        let real = SparseCholesky::new(&real_a).unwrap();
        assert!(!real.is_complex(), "{name}");
        let y = real.solve(&b).unwrap();
        let difference = x.iter().zip(&y).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / y.iter().fold(0.0f64, |m, y| m.max(y.abs()));
        println!(
            "{name}: n = {}, residual {residual:.1e}, nnz(L) complex {} real {}, solutions differ by {difference:.1e}",
            a.rows(),
            complex.factor_nnz(),
            real.factor_nnz()
        );
        assert!(residual < 1e-13, "{name}: residual {residual}");
        assert!(difference < 1e-12, "{name}: the complex and real factors' solutions differ by {difference}");
        // One complex entry per 2×2 block of the real factor (whose relaxed supernodes store a few more zeros).
        let ratio = real.factor_nnz() as f64 / complex.factor_nnz() as f64;
        assert!(ratio > 3.3, "{name}: the real factor stores {ratio:.2}× the complex one's entries");
    }
}

/// A scalar operator on both coordinates of a map (A ⊗ I, β = 0) is the
/// real form of a real matrix: also factored as complex, and exact.
#[test]
fn a_scalar_operator_on_both_coordinates_is_factored_once() {
    let a = heat(&generate::grid_zigzag(25, 25, 0.25), 0.01);
    let n = a.rows();
    let (mut indptr, mut indices, mut values) = (vec![0u32], Vec::new(), Vec::new());
    for i in 0..n {
        for c in 0..2 {
            for (j, &v) in a.outer_view(i).unwrap().iter() {
                indices.push((2 * j + c) as u32);
                values.push(v);
            }
            indptr.push(indices.len() as u32);
        }
    }
    let both = csr_from_raw((2 * n, 2 * n), indptr, indices, values).unwrap();
    let factor = SparseCholesky::new(&both).unwrap();
    assert!(factor.is_complex());
    let b = rhs(2 * n);
    let residual = relative_residual(&both, &factor.solve(&b).unwrap(), &b);
    assert!(residual < 1e-13, "residual {residual}");
}

/// Refactoring a complex factor with new values of the same form stays
/// complex; values that leave the form are factored as a real matrix. Both
/// solve exactly, and an indefinite complex form names a column of its own.
#[test]
fn complex_factors_refactor_and_fail_by_name() {
    let mesh = generate::cube_sphere(10);
    let mut factor = SparseCholesky::new(&vector_heat(&mesh, 0.01)).unwrap();
    let next = vector_heat(&mesh, 0.1);
    factor.refactor(&next).unwrap();
    assert!(factor.is_complex());
    let b = rhs(next.rows());
    let residual = relative_residual(&next, &factor.solve(&b).unwrap(), &b);
    assert!(residual < 1e-13, "residual {residual}");
    let off_form = nudged(&next, 1e-3);
    factor.refactor(&off_form).unwrap();
    assert!(!factor.is_complex());
    let residual = relative_residual(&off_form, &factor.solve(&b).unwrap(), &b);
    assert!(residual < 1e-13, "residual {residual}");
    match SparseCholesky::new(&(&vector_heat(&mesh, 0.01) * -1.0)) {
        Err(SolveError::Factorization { column, .. }) => assert!(column % 2 == 0 && column < next.rows(), "column {column}"),
        other => panic!("expected a factorization error, got {other:?}"),
    }
}

/// Above `MANY_ROOTS_SIZE` a piece is split from several searches: on a
/// cube sphere the search from the pseudo-peripheral vertex (a corner)
/// meets the middle in a belt of diagonal steps, one from near a face
/// centre in the shorter square belt.
#[test]
fn large_pieces_are_split_from_several_searches() {
    use polyddg::solve::ordering::{EXTRA_ROOTS, MANY_ROOTS_SIZE};
    let mesh = generate::cube_sphere(90);
    assert!(mesh.vertex_count() > MANY_ROOTS_SIZE && EXTRA_ROOTS > 0);
    let factor = SparseCholesky::new(&heat(&mesh, 0.01)).unwrap();
    let per_vertex = factor.multiply_adds() / mesh.vertex_count() as f64;
    println!("cube sphere, {} vertices: {per_vertex:.0} multiply-adds per vertex", mesh.vertex_count());
    // Measured 4,689 (5,336 from the pseudo-peripheral search alone, or with one more search).
    assert!(per_vertex < 5_000.0, "{per_vertex} multiply-adds per vertex");
}

/// A dense matrix has no fill to reduce and one supernode: its factor stores
/// the n (n + 1) / 2 entries of the lower triangle, and its column with c
/// entries below the diagonal costs c (c + 1) / 2 multiply-adds, in all
/// (n − 1) n (n + 1) / 6. The complex form of a dense Hermitian matrix
/// counts complex entries, so the same numbers. The bordered solves weigh a
/// border against this count of a refactorization.
#[test]
fn a_dense_factor_counts_its_triangle_and_its_updates() {
    let n = 7;
    let coupling = |i: usize, j: usize| if i == j { n as f64 + 1.0 } else { 1.0 / (1.0 + (i + j) as f64) };
    let mut tri = sprs::TriMatI::<f64, u32>::new((n, n));
    let mut hermitian = sprs::TriMatI::<f64, u32>::new((2 * n, 2 * n));
    for i in 0..n {
        for j in 0..n {
            tri.add_triplet(i, j, coupling(i, j));
            // α + iβ with β antisymmetric: Hermitian, as 2×2 blocks αI + βJ.
            let (alpha, beta) = (coupling(i, j), if i == j { 0.0 } else { 0.1 * (i as f64 - j as f64) });
            for (r, c, v) in [(0, 0, alpha), (1, 1, alpha), (0, 1, -beta), (1, 0, beta)] {
                hermitian.add_triplet(2 * i + r, 2 * j + c, v);
            }
        }
    }
    let expected = (n * (n + 1) / 2, ((n - 1) * n * (n + 1) / 6) as f64);
    for (name, a) in [("real", tri.to_csr::<u32>()), ("complex", hermitian.to_csr::<u32>())] {
        let factor = SparseCholesky::new(&a).unwrap();
        assert_eq!(factor.is_complex(), name == "complex");
        assert_eq!((factor.factor_nnz(), factor.multiply_adds()), expected, "{name}");
        let b = rhs(a.rows());
        assert!(relative_residual(&a, &factor.solve(&b).unwrap(), &b) < 1e-14, "{name}");
    }
}
