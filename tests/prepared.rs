//! Reuse for interactive work: a prepared solver (matrix + preconditioner +
//! last solution), masked constraints, progress and cancellation, the
//! multigrid-preconditioned eigen-solver and direction-field re-solves.

use nalgebra::Vector3;
use polyddg::apps::direction_field::{DirectionFieldOptions, DirectionFieldSolver};
use polyddg::apps::poisson::solve_with_fixed;
use polyddg::solve::{
    smallest_eigenpairs_with, Amg, AmgOptions, EigenOptions, LinearSolver, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver,
    Progress,
};
use polyddg::{dec, generate, SolveError};

fn grid_problem() -> (polyddg::Csr, Vec<f64>, Vec<Option<f64>>) {
    let mesh = generate::grid_zigzag(70, 70, 0.3);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let boundary = mesh.topology().boundary_vertices(mesh.vertex_count());
    let fixed = (0..mesh.vertex_count()).map(|v| boundary[v].then(|| mesh.positions()[v].x.sin())).collect();
    let rhs = dec::vertex_areas(&mesh).iter().zip(mesh.positions()).map(|(a, p)| a * (p.x * p.y).cos()).collect();
    (l, rhs, fixed)
}

#[test]
fn masked_solves_match_the_reduced_system_and_warm_starts_pay_off() {
    let (l, rhs, fixed) = grid_problem();
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    let reduced = solve_with_fixed(&l, &rhs, &fixed, PreconditionerKind::Amg, &options).unwrap();
    let mut solver = PreparedSolver::new(l.clone(), PreconditionerKind::Amg, &AmgOptions::default()).unwrap();
    let first = solver.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).unwrap();
    let scale = reduced.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let difference = first.x.iter().zip(&reduced.x).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(difference < 1e-8 * scale, "masked and reduced solutions differ by {difference}");
    for (x, f) in first.x.iter().zip(&fixed) {
        if let Some(v) = f {
            assert_eq!(x, v, "fixed values are kept exactly");
        }
    }
    // A nearby right-hand side: the warm start needs a fraction of the iterations.
    let nearby: Vec<f64> = rhs.iter().enumerate().map(|(i, b)| b * (1.0 + 1e-4 * ((i % 7) as f64 - 3.0))).collect();
    let second = solver.solve_with(&nearby, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).unwrap();
    let cold = solver.solve_with(&nearby, &options, PreparedSolve { fixed: Some(&fixed), cold: true, ..Default::default() }).unwrap();
    eprintln!("first solve {} iterations, warm re-solve {}, cold re-solve {}", first.iterations, second.iterations, cold.iterations);
    assert!(2 * second.iterations <= first.iterations && second.iterations < cold.iterations);
    // Moved constraints (some freed, one more fixed): the solver follows them.
    let mut moved = fixed.clone();
    moved.iter_mut().step_by(3).for_each(|v| *v = None);
    moved[2000] = Some(1.0);
    let again = solver.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&moved), ..Default::default() }).unwrap();
    let reference = solve_with_fixed(&l, &rhs, &moved, PreconditionerKind::IncompleteCholesky, &options).unwrap();
    let difference = again.x.iter().zip(&reference.x).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(difference < 1e-8 * scale && again.iterations < 60, "{difference}, {} iterations", again.iterations);
}

#[test]
fn progress_is_reported_and_a_monitor_can_cancel() {
    let (l, rhs, fixed) = grid_problem();
    let mut solver = PreparedSolver::new(l, PreconditionerKind::IncompleteCholesky, &AmgOptions::default()).unwrap();
    let mut seen: Vec<Progress> = Vec::new();
    let mut record = |p: Progress| {
        seen.push(p);
        true
    };
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    let solved = solver
        .solve_with(
            &rhs,
            &options,
            PreparedSolve { fixed: Some(&fixed), monitor: Some(&mut record), monitor_every: 10, ..Default::default() },
        )
        .unwrap();
    assert_eq!(seen.first().map(|p| p.iteration), Some(0));
    assert!(seen.len() == 1 + solved.iterations / 10 - usize::from(solved.iterations % 10 == 0), "{} reports", seen.len());
    assert!(seen.windows(2).all(|w| w[1].iteration == w[0].iteration + 10));
    let mut stop = |p: Progress| p.iteration < 5;
    let cancelled = solver.solve_with(
        &rhs,
        &options,
        PreparedSolve { fixed: Some(&fixed), cold: true, monitor: Some(&mut stop), monitor_every: 1, ..Default::default() },
    );
    match cancelled {
        Err(SolveError::Cancelled { iterations: 5, .. }) => {}
        other => panic!("expected a cancellation at iteration 5, got {other:?}"),
    }
    // The solver still works after a cancelled solve.
    assert!(solver.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).is_ok());
}

#[test]
fn multigrid_preconditioned_eigen_solver_finds_the_sphere_spectrum() {
    let mesh = generate::cube_sphere(24);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let mass = dec::vertex_areas(&mesh);
    let amg =
        Amg::new(&(&l + &polyddg::sparse::diagonal(&mass.iter().map(|m| 1e-2 * m).collect::<Vec<_>>())), &AmgOptions::default()).unwrap();
    let ones = vec![vec![1.0; mesh.vertex_count()]];
    let options = EigenOptions { shift: Some(1e-2), ..EigenOptions::default() };
    let eig = smallest_eigenpairs_with(&l, &mass, 4, &ones, &options, Some(&amg)).unwrap();
    eprintln!("cube sphere eigenvalues {:?} in {} LOBPCG iterations", eig.values, eig.iterations);
    for k in 0..3 {
        assert!((eig.values[k] - 2.0).abs() < 0.02, "σ{k} = {}", eig.values[k]);
    }
    assert!((eig.values[3] - 6.0).abs() < 0.1, "σ3 = {}", eig.values[3]);
    for v in &eig.vectors {
        assert!(v.iter().zip(&mass).map(|(x, m)| x * m).sum::<f64>().abs() < 1e-9, "the constant vector must be excluded");
    }
}

#[test]
fn direction_field_re_solves_reuse_the_hierarchy() {
    let mesh = generate::cube_sphere(30);
    let nv = mesh.vertex_count();
    let mut solver = DirectionFieldSolver::new(&mesh, 4, 1.0).unwrap();
    let mut constraints = vec![(0, Vector3::new(0.3, 1.0, 0.2)), (nv / 2, Vector3::new(1.0, 0.0, 0.0))];
    let options = |c: &[(usize, Vector3<f64>)]| DirectionFieldOptions {
        degree: 4,
        constraints: c.to_vec(),
        tolerance: Some(1e-8),
        // The multigrid path (Auto factors from the second constrained solve on).
        solver: LinearSolver::Multigrid,
        ..Default::default()
    };
    let first = solver.solve(&mesh, &options(&constraints)).unwrap();
    constraints.push((nv / 3, Vector3::new(0.0, 0.0, 1.0)));
    let second = solver.solve(&mesh, &options(&constraints)).unwrap();
    let fresh = polyddg::apps::direction_field::smoothest_direction_field(&mesh, &options(&constraints)).unwrap();
    eprintln!("first {} iterations, after adding a constraint {}, from scratch {}", first.iterations, second.iterations, fresh.iterations);
    assert!(second.iterations <= fresh.iterations && first.iterations < 40);
    let difference = second.power.iter().zip(&fresh.power).fold(0.0f64, |m, (a, b)| m.max((a - b).norm()));
    assert!(difference < 1e-6, "re-solve and fresh solve differ by {difference}");
    let total: f64 = second.singularities.iter().map(|s| s.index).sum();
    assert!((total - 2.0).abs() < 1e-9, "indices sum to χ = 2, got {total}");
    assert!(solver.solve(&generate::cube_sphere(5), &options(&[])).is_err(), "a different mesh is refused");
}

#[test]
fn a_diagonal_shift_keeps_the_preconditioner_useful() {
    // M + tL for a new t, written as a shift of (M + t₀L) scaled: the
    // hierarchy of the first matrix still preconditions the shifted one.
    let mesh = generate::cube_sphere(30);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let mass = dec::vertex_areas(&mesh);
    let h2 = mesh.mean_edge_length().powi(2);
    let a = &polyddg::sparse::diagonal(&mass) + &(&l * h2);
    let b: Vec<f64> = mass.iter().enumerate().map(|(i, m)| m * ((i % 5) as f64 - 2.0)).collect();
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    let mut solver = PreparedSolver::new(a, PreconditionerKind::Amg, &AmgOptions::default()).unwrap();
    let before = solver.solve_with(&b, &options, PreparedSolve { cold: true, ..Default::default() }).unwrap();
    solver.shift_diagonal(&mass).unwrap(); // 2M + h²L
    let shifted = solver.solve_with(&b, &options, PreparedSolve { cold: true, ..Default::default() }).unwrap();
    let reference = polyddg::solve::solve_symmetric(solver.matrix(), &b, None, PreconditionerKind::IncompleteCholesky, &options).unwrap();
    let difference = shifted.x.iter().zip(&reference.x).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!("M + h²L: {} iterations; shifted to 2M + h²L with the old hierarchy: {}", before.iterations, shifted.iterations);
    assert!(difference < 1e-8 * reference.x.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    assert!(shifted.iterations <= before.iterations + 10 && solver.builds() == 1);
    solver.rebuild().unwrap();
    assert_eq!(solver.builds(), 2);
    assert!(solver.shift_diagonal(&mass[1..]).is_err());
}

/// The 4-direction vector Laplacian of a 9.6k-vertex cube sphere: vertex
/// count, L^∇ (2V × 2V) and the lumped mass repeated per unknown.
fn sphere_cross_field_system() -> (usize, polyddg::Csr, Vec<f64>) {
    let mesh = generate::cube_sphere(40);
    let connection = polyddg::vector::Connection::levi_civita(&mesh).unwrap();
    let a = polyddg::vector::vector_laplacian(&mesh, &connection, 1.0, 4).unwrap();
    let mass = dec::vertex_areas(&mesh).iter().flat_map(|&m| [m, m]).collect();
    (mesh.vertex_count(), a, mass)
}

/// A preconditioner with only `apply`: the trait's default masking, no fitting.
struct MaskedOnly(Amg);

impl polyddg::solve::Preconditioner for MaskedOnly {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        self.0.apply(r, z)
    }
}

#[test]
fn the_hierarchy_fits_changed_constraints_like_a_rebuild() {
    use polyddg::solve::{pcg_with, PcgControl, Preconditioner};
    let (nv, a, lumped) = sphere_cross_field_system();
    let mass: Vec<f64> = lumped.iter().map(|m| 1e-6 * m).collect();
    let basis = &a + &polyddg::sparse::diagonal(&mass);
    let constrain = |vertices: &[usize]| {
        let mut fixed = vec![None; 2 * nv];
        for (k, &v) in vertices.iter().enumerate() {
            let angle = 0.7 * k as f64 + 0.2;
            fixed[2 * v] = Some(angle.cos());
            fixed[2 * v + 1] = Some(angle.sin());
        }
        fixed
    };
    let fixed = constrain(&[0, nv / 3, nv / 2, nv / 7]);
    let mask: Vec<bool> = fixed.iter().map(Option::is_some).collect();
    let x0: Vec<f64> = fixed.iter().map(|f| f.unwrap_or(0.0)).collect();
    let rhs = vec![0.0; 2 * nv];
    let options = PcgOptions { tolerance: 1e-9, ..Default::default() };
    let solve = |p: &dyn Preconditioner| {
        pcg_with(&a, &rhs, Some(&x0), p, &options, PcgControl { fixed: Some(&mask), ..Default::default() }).unwrap()
    };
    // The hierarchy of the unconstrained matrix, masked only.
    let masked = solve(&MaskedOnly(Amg::new(&basis, &AmgOptions::vector()).unwrap()));
    // A hierarchy built for the constrained matrix (fixed rows and columns replaced by their diagonal).
    let mut pinned = sprs::TriMatI::<f64, u32>::new((2 * nv, 2 * nv));
    for (i, row) in basis.outer_iterator().enumerate() {
        for (j, &v) in row.iter().filter(|&(j, _)| (!mask[i] && !mask[j]) || i == j) {
            pinned.add_triplet(i, j, v);
        }
    }
    let rebuilt = solve(&Amg::new(&pinned.to_csr(), &AmgOptions::vector()).unwrap());
    // The prepared solver fits its hierarchy to the constraints instead.
    let mut prepared = PreparedSolver::with_basis(a.clone(), basis.clone(), PreconditionerKind::Amg, &AmgOptions::vector()).unwrap();
    let fitted = prepared.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).unwrap();
    eprintln!(
        "masked only {}, rebuilt for the constraints {}, fitted {} iterations",
        masked.iterations, rebuilt.iterations, fitted.iterations
    );
    assert!(fitted.iterations <= rebuilt.iterations + 1 && fitted.iterations < masked.iterations);
    let scale = masked.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let difference = fitted.x.iter().zip(&masked.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(difference < 1e-7 * scale, "fitted and masked solutions differ by {difference}");
    assert_eq!(prepared.builds(), 1, "fitting is not rebuilding");
    // Other constraints, then none: the fit follows, and a cold solve from
    // the refitted hierarchy agrees with a fresh solver's.
    for vertices in [&[5, nv / 4][..], &[]] {
        let fixed = constrain(vertices);
        let b: Vec<f64> =
            if vertices.is_empty() { mass.iter().enumerate().map(|(i, m)| m * (i % 5) as f64).collect() } else { rhs.clone() };
        let refit = prepared.solve_with(&b, &options, PreparedSolve { fixed: Some(&fixed), cold: true, ..Default::default() }).unwrap();
        let mut fresh = PreparedSolver::with_basis(a.clone(), basis.clone(), PreconditionerKind::Amg, &AmgOptions::vector()).unwrap();
        let reference = fresh.solve_with(&b, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).unwrap();
        assert_eq!(refit.iterations, reference.iterations, "{} constraints", vertices.len());
        let difference = refit.x.iter().zip(&reference.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(difference <= 1e-12 * reference.x.iter().fold(1.0f64, |m, v| m.max(v.abs())), "{difference}");
    }
}

#[test]
fn products_from_the_last_sweep_give_the_multiplied_solves() {
    // A prepared solver takes A p from its multigrid's last sweep when its
    // basis differs from A only on the diagonal (and its pinned set is fixed).
    // The same preconditioner with CG's own products must give the same
    // iterates up to rounding: same iterations, same solution, and a true
    // residual as small as the reported one.
    use polyddg::solve::pcg_with;
    let (nv, a, mass) = sphere_cross_field_system();
    let shift: Vec<f64> = mass.iter().map(|m| 1e-6 * m).collect();
    let basis = &a + &polyddg::sparse::diagonal(&shift);
    let mut fixed = vec![None; 2 * nv];
    for (k, v) in [0, nv / 3, nv / 2].into_iter().enumerate() {
        fixed[2 * v] = Some((0.9 * k as f64).cos());
        fixed[2 * v + 1] = Some((0.9 * k as f64).sin());
    }
    let mask: Vec<bool> = fixed.iter().map(Option::is_some).collect();
    let x0: Vec<f64> = fixed.iter().map(|f| f.unwrap_or(0.0)).collect();
    let b: Vec<f64> = mass.iter().enumerate().map(|(i, m)| m * ((i % 7) as f64 - 3.0)).collect();
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    let mut prepared = PreparedSolver::with_basis(a.clone(), basis, PreconditionerKind::Amg, &AmgOptions::vector()).unwrap();
    let swept = prepared.solve_with(&b, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).unwrap();
    let multiplied = pcg_with(&a, &b, Some(&x0), prepared.preconditioner(), &options, control_for(&mask)).unwrap();
    let scale = multiplied.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let difference = swept.x.iter().zip(&multiplied.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    eprintln!(
        "products from the sweep: {} iterations, multiplied: {}; solutions differ by {difference:.1e} of {scale:.1e}",
        swept.iterations, multiplied.iterations
    );
    assert!(swept.iterations.abs_diff(multiplied.iterations) <= 1);
    assert!(difference <= 1e-8 * scale);
    // The true residual of the free rows against the effective right-hand side.
    let ax = polyddg::sparse::mul_vec(&a, &swept.x);
    let boundary: Vec<f64> = x0.iter().zip(&mask).map(|(x, &f)| if f { *x } else { 0.0 }).collect();
    let ab = polyddg::sparse::mul_vec(&a, &boundary);
    let norm = |v: Vec<f64>| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let residual = norm((0..2 * nv).map(|i| if mask[i] { 0.0 } else { b[i] - ax[i] }).collect());
    let effective = norm((0..2 * nv).map(|i| if mask[i] { 0.0 } else { b[i] - ab[i] }).collect());
    assert!(residual <= 2e-10 * effective, "true relative residual {:.2e}", residual / effective);
    assert!(swept.x.iter().zip(&x0).zip(&mask).all(|((x, x0), &f)| !f || x == x0), "fixed values moved");
    // After a shift of A the correction follows: the shifted system solves alike.
    prepared.shift_diagonal(&mass).unwrap();
    let shifted = prepared.solve_with(&b, &options, PreparedSolve { fixed: Some(&fixed), cold: true, ..Default::default() }).unwrap();
    let reference = pcg_with(prepared.matrix(), &b, Some(&x0), prepared.preconditioner(), &options, control_for(&mask)).unwrap();
    let difference = shifted.x.iter().zip(&reference.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(difference <= 1e-8 * reference.x.iter().fold(0.0f64, |m, v| m.max(v.abs())), "after the shift: {difference}");
}

fn control_for(mask: &[bool]) -> polyddg::solve::PcgControl<'_> {
    polyddg::solve::PcgControl { fixed: Some(mask), ..Default::default() }
}

#[test]
fn products_from_the_last_sweep_keep_a_constant_nullspace() {
    // A closed mesh's Laplacian, solved with its constant kernel projected
    // out: z loses its mean after every V-cycle, and so must the product.
    let mesh = generate::cube_sphere(40);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let b: Vec<f64> = dec::vertex_areas(&mesh).iter().zip(mesh.positions()).map(|(a, p)| a * (p.x * p.y + p.z)).collect();
    let options = PcgOptions { tolerance: 1e-10, constant_nullspace: true, ..Default::default() };
    let mut prepared = PreparedSolver::new(l.clone(), PreconditionerKind::Amg, &AmgOptions::default()).unwrap();
    let swept = prepared.solve(&b, &options).unwrap();
    let multiplied = polyddg::solve::pcg(&l, &b, None, prepared.preconditioner(), &options).unwrap();
    let scale = multiplied.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let difference = swept.x.iter().zip(&multiplied.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    eprintln!(
        "Neumann: {} against {} iterations, solutions differ by {difference:.1e} of {scale:.1e}",
        swept.iterations, multiplied.iterations
    );
    assert!(swept.iterations.abs_diff(multiplied.iterations) <= 1 && difference <= 1e-8 * scale);
}

#[test]
fn a_shifted_solver_solves_as_one_given_the_shifted_basis() {
    // PreparedSolver::shifted builds the multigrid of A + diag(s) without
    // forming the sum (from A's complex form when it has one) and forms the
    // sum only for a rebuild with pinned entries. It must solve exactly as
    // with_basis given A + diag(s): same iterations, same solutions, with
    // no, few (fitted) and many (rebuilt) fixed entries, on the vector
    // Laplacian (complex), with a shift that breaks the complex structure,
    // and on a scalar Laplacian.
    let (nv, a, mass) = sphere_cross_field_system();
    let scale = 0.05 * polyddg::sparse::diagonal_of(&a).iter().zip(&mass).map(|(d, m)| d / m).fold(0.0, f64::max);
    let paired: Vec<f64> = mass.iter().map(|m| scale * m).collect();
    let unpaired: Vec<f64> = paired.iter().enumerate().map(|(i, s)| if i % 2 == 0 { *s } else { 0.5 * s }).collect();
    let sphere = generate::cube_sphere(20);
    let scalar = &dec::laplacian(&sphere, 1.0).unwrap() + &polyddg::sparse::diagonal(&dec::vertex_areas(&sphere));
    let scalar_shift: Vec<f64> = (0..scalar.rows()).map(|i| 1e-3 * (1.0 + (i % 3) as f64)).collect();
    let cases = [("complex", &a, &paired, AmgOptions::vector()), ("unpaired", &a, &unpaired, AmgOptions::vector())];
    let scalar_case = [("scalar", &scalar, &scalar_shift, AmgOptions::default())];
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    for (name, a, shift, amg) in cases.into_iter().chain(scalar_case) {
        let n = a.rows();
        let basis = a + &polyddg::sparse::diagonal(shift);
        let mut shifted = PreparedSolver::shifted(a.clone(), shift, PreconditionerKind::Amg, &amg).unwrap();
        let mut reference = PreparedSolver::with_basis(a.clone(), basis, PreconditionerKind::Amg, &amg).unwrap();
        let b: Vec<f64> = (0..n).map(|i| ((i % 7) as f64 - 3.0) * 1e-3).collect();
        let few: Vec<Option<f64>> = (0..n).map(|i| (i % 997 == 0).then_some(0.5)).collect();
        let many: Vec<Option<f64>> = (0..n).map(|i| (i % 9 < 2).then(|| (i as f64).sin())).collect();
        for (label, fixed) in [("none", None), ("few", Some(&few[..])), ("many", Some(&many[..]))] {
            let request = || PreparedSolve { fixed, cold: true, ..Default::default() };
            let x = shifted.solve_with(&b, &options, request()).unwrap();
            let y = reference.solve_with(&b, &options, request()).unwrap();
            let largest = y.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let difference = x.x.iter().zip(&y.x).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
            eprintln!("{name}, {label} fixed: {} and {} iterations, solutions differ by {difference:.1e}", x.iterations, y.iterations);
            assert_eq!(x.iterations, y.iterations, "{name}, {label} fixed");
            assert!(difference <= 1e-9 * largest, "{name}, {label} fixed: {difference:.1e} of {largest:.1e}");
        }
        assert_eq!(shifted.builds(), reference.builds(), "{name}");
    }
    // Bad shifts are refused by name.
    let short = PreparedSolver::shifted(a.clone(), &paired[1..], PreconditionerKind::Amg, &AmgOptions::vector());
    assert!(matches!(short, Err(SolveError::DimensionMismatch(m)) if m.contains("shift")));
    let mut nan = paired.clone();
    nan[3] = f64::NAN;
    assert!(matches!(
        PreparedSolver::shifted(a.clone(), &nan, PreconditionerKind::Amg, &AmgOptions::vector()),
        Err(SolveError::NonFinite(_))
    ));
    let _ = nv;
}

/// A hierarchy rebuilt with constraints pinned has lost their couplings:
/// freeing some of them (an undone stroke, a moved boundary) rebuilds it,
/// and the solve converges as a fresh solver's does.
#[test]
fn freeing_pinned_entries_rebuilds_the_hierarchy() {
    let (l, rhs, fixed) = grid_problem();
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    let mut solver = PreparedSolver::new(l.clone(), PreconditionerKind::Amg, &AmgOptions::default()).unwrap();
    // The boundary holds more than one in fifty of the vertices, so the hierarchy is rebuilt with them pinned.
    let n = l.rows();
    assert!(fixed.iter().filter(|v| v.is_some()).count() > n / 50);
    solver.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&fixed), ..Default::default() }).unwrap();
    assert_eq!(solver.builds(), 2);
    // Free every seventh of them, fewer than one in fifty of the vertices.
    let mut fewer = fixed.clone();
    fewer.iter_mut().filter(|v| v.is_some()).step_by(7).for_each(|v| *v = None);
    let freed = fixed.iter().zip(&fewer).filter(|(a, b)| a.is_some() && b.is_none()).count();
    assert!(freed > 0 && freed <= n / 50);
    let again = solver.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&fewer), cold: true, ..Default::default() }).unwrap();
    let mut fresh = PreparedSolver::new(l, PreconditionerKind::Amg, &AmgOptions::default()).unwrap();
    let reference = fresh.solve_with(&rhs, &options, PreparedSolve { fixed: Some(&fewer), ..Default::default() }).unwrap();
    // Measured: 18 and 18 (26 when the pinned hierarchy was only refitted).
    eprintln!("{freed} of {n} freed: {} iterations, a fresh solver {}", again.iterations, reference.iterations);
    assert_eq!(solver.builds(), 3, "freeing pinned entries rebuilds");
    assert!(again.iterations <= reference.iterations + 1, "{} iterations, a fresh solver {}", again.iterations, reference.iterations);
}

/// PreparedSolver::shifted_hermitian takes the complex form (the smoothest
/// field's solver) and forms the real one only when a call needs it: the
/// matrix itself, a rebuild with many pinned entries, a diagonal shift. It
/// must solve bit for bit as `shifted` given the real form: the same
/// hierarchy, products and iterations.
#[test]
fn a_solver_from_the_complex_form_solves_as_one_from_the_real_form_bit_for_bit() {
    let mesh = generate::cube_sphere(24);
    let connection = polyddg::vector::Connection::levi_civita(&mesh).unwrap();
    let complex = polyddg::vector::vector_laplacian_complex(&mesh, &connection, 1.0, 4).unwrap();
    let real = polyddg::vector::vector_laplacian(&mesh, &connection, 1.0, 4).unwrap();
    let mass: Vec<f64> = dec::vertex_areas(&mesh).iter().flat_map(|&m| [m, m]).collect();
    let paired: Vec<f64> = mass.iter().map(|m| 1e-3 * m).collect();
    let unpaired: Vec<f64> = paired.iter().enumerate().map(|(i, s)| if i % 2 == 0 { *s } else { 0.5 * s }).collect();
    let options = PcgOptions { tolerance: 1e-10, ..Default::default() };
    let n = real.rows();
    let b: Vec<f64> = (0..n).map(|i| ((i % 7) as f64 - 3.0) * 1e-3).collect();
    let few: Vec<Option<f64>> = (0..n).map(|i| (i % 997 == 0).then_some(0.5)).collect();
    let many: Vec<Option<f64>> = (0..n).map(|i| (i % 9 < 2).then(|| (i as f64).sin())).collect();
    for (name, shift) in [("paired", &paired), ("unpaired", &unpaired)] {
        let mut from_complex = PreparedSolver::shifted_hermitian(complex.clone(), shift, &AmgOptions::vector()).unwrap();
        let mut from_real = PreparedSolver::shifted(real.clone(), shift, PreconditionerKind::Amg, &AmgOptions::vector()).unwrap();
        assert_eq!(from_complex.hermitian_lower(), from_real.hermitian_lower(), "{name}");
        // "many" rebuilds the hierarchy with pinned entries, from the real form.
        for (label, fixed) in [("none", None), ("few", Some(&few[..])), ("many", Some(&many[..])), ("none again", None)] {
            let request = || PreparedSolve { fixed, cold: true, ..Default::default() };
            let x = from_complex.solve_with(&b, &options, request()).unwrap();
            let y = from_real.solve_with(&b, &options, request()).unwrap();
            assert_eq!((x.iterations, &x.x), (y.iterations, &y.x), "{name}, {label} fixed");
        }
        assert_eq!(from_complex.builds(), from_real.builds(), "{name}");
        assert!(from_complex.builds() > 1, "{name}: the many fixed entries rebuilt the hierarchy");
        assert_eq!(from_complex.matrix(), &real, "{name}");
        from_complex.shift_diagonal(shift).unwrap();
        from_real.shift_diagonal(shift).unwrap();
        let x = from_complex.solve_with(&b, &options, PreparedSolve { cold: true, ..Default::default() }).unwrap();
        let y = from_real.solve_with(&b, &options, PreparedSolve { cold: true, ..Default::default() }).unwrap();
        assert_eq!((x.iterations, &x.x), (y.iterations, &y.x), "{name}, shifted again");
    }
    // Its input is checked as the real form's is.
    let mut nan = complex.clone();
    nan.data_mut()[5] = polyddg::sparse::Complex::new(f64::NAN, 0.0);
    assert!(matches!(PreparedSolver::shifted_hermitian(nan, &paired, &AmgOptions::vector()), Err(SolveError::NonFinite(_))));
    // An infinite diagonal entry is its own conjugate, so only the finiteness check catches it.
    let mut infinite = complex.clone();
    *infinite.get_mut(0, 0).unwrap() = polyddg::sparse::Complex::new(f64::INFINITY, 0.0);
    let refused = PreparedSolver::shifted_hermitian(infinite, &paired, &AmgOptions::vector());
    assert!(matches!(refused, Err(SolveError::NonFinite(_))), "{:?}", refused.err());
    let short = PreparedSolver::shifted_hermitian(complex.clone(), &paired[1..], &AmgOptions::vector());
    assert!(matches!(short, Err(SolveError::DimensionMismatch(m)) if m.contains("shift")));
    // A row too dense for the solvers, named as in the real form (its rows 2i, 2i + 1 hold 2 × 129 entries).
    let hub = 129;
    let mut t = sprs::TriMatI::<polyddg::sparse::Complex, u32>::new((hub, hub));
    for j in 0..hub {
        t.add_triplet(j, j, polyddg::sparse::Complex::new(hub as f64, 0.0));
        if j > 0 {
            t.add_triplet(0, j, polyddg::sparse::Complex::new(-0.5, 0.25));
            t.add_triplet(j, 0, polyddg::sparse::Complex::new(-0.5, -0.25));
        }
    }
    let dense: polyddg::sparse::ComplexCsr = t.to_csr();
    let ones = vec![1.0; 2 * hub];
    let expected = PreparedSolver::shifted(polyddg::sparse::real_form(&dense), &ones, PreconditionerKind::Amg, &AmgOptions::vector());
    assert!(matches!(expected, Err(SolveError::DenseRow { row: 0, entries: 258, .. })), "{:?}", expected.err());
    let refused = PreparedSolver::shifted_hermitian(dense, &ones, &AmgOptions::vector());
    assert!(matches!(refused, Err(SolveError::DenseRow { row: 0, entries: 258, .. })), "{:?}", refused.err());
    // A matrix that is not Hermitian is refused as its real form would be.
    let mut skew = complex.clone();
    let off = skew.indices().iter().position(|&j| j != 0).unwrap();
    skew.data_mut()[off] += polyddg::sparse::Complex::new(0.25, 0.0);
    let refused = PreparedSolver::shifted_hermitian(skew, &paired, &AmgOptions::vector());
    assert!(matches!(refused, Err(SolveError::NotSymmetric { .. })), "{:?}", refused.err());
}
