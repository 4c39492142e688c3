//! Solves with a factor of A pinned at one held set H₀ (the *base*) for a
//! nearby held set H, without factoring again: the held sets of an editor
//! grow and shrink by a few nodes at a time (a stroke drawn and undone, a
//! handle added), and a numeric refactorization costs hundreds of solves.
//!
//! Commentary: let P₀ be A pinned at H₀ (identity rows and columns there),
//! with P P₀ Pᵀ = L Lᴴ. The new set holds S = H ∖ H₀ more and frees
//! R = H₀ ∖ H. On the base's free nodes F₀ the system keeps P₀'s rows, plus
//! the couplings B = A[F₀, R] to the freed unknowns y, while the rows of S
//! give way to multipliers μ that hold x_S at its values:
//!
//! ```text
//! P₀ x + B y − E_S μ = c,    Bᴴ x + A_RR y = d_R,    E_Sᴴ x = g_S,
//! ```
//!
//! with c = b − A g on F₀ (g the values held in both sets), g on H ∩ H₀ and
//! 0 on R. With Q = [B, E_S] and w = (y, −μ), x = P₀⁻¹ (c − Q w), and the
//! border is the small Hermitian system (Qᴴ P₀⁻¹ Q − blockdiag(A_RR, 0)) w
//! = Qᴴ P₀⁻¹ c − (d_R, g_S). Qᴴ P₀⁻¹ Q = Wᴴ W with W = L⁻¹ P Q, whose
//! columns are forward substitutions of sparse columns and are themselves
//! sparse: nonzero only on the supernodes from their entries up to the root
//! of the elimination tree. So a solve is one forward substitution of c,
//! the border's products, a dense solve of its size and one backward
//! substitution; the columns and their products are kept for the next call.
//! The border's matrix is indefinite (its R block is minus a Schur
//! complement, its S block a principal block of P₀⁻¹): it is solved by LU
//! with partial pivoting.

use super::dense::Tile;
use super::pinned::Stored;
use super::symbolic::Symbolic;
use super::Numeric;
use crate::sparse::{Complex, Scalar};

/// A border unknown: a node held in H and not in the base, or held in the
/// base and freed in H.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Key {
    Freed(u32),
    Held(u32),
}

/// The nonzeros of a forward substitution, in the factor's order (ascending).
#[derive(Debug, Clone)]
struct SparseColumn<T> {
    rows: Vec<u32>,
    values: Vec<T>,
}

impl<T: Scalar> SparseColumn<T> {
    /// wᴴ y for a dense y. (Not inlined: one loop serves the Gram matrix and
    /// the right-hand side, which keeps the wasm small.)
    #[inline(never)]
    fn dot(&self, y: &[T]) -> T {
        let mut sum = T::default();
        for (&r, &v) in self.rows.iter().zip(&self.values) {
            sum += v.conj() * y[r as usize];
        }
        sum
    }

    /// y ← y − weight w.
    #[inline(never)]
    fn subtract_from(&self, y: &mut [T], weight: T) {
        for (&r, &v) in self.rows.iter().zip(&self.values) {
            y[r as usize] -= v * weight;
        }
    }
}

/// The unknowns of a factor: real entries, or (re, im) pairs of a complex factor.
pub(super) trait Node: Tile {
    /// Real unknowns per node.
    const WIDTH: usize;
    /// Node `v` of the real vector `x`.
    fn gather(x: &[f64], v: usize) -> Self;
    /// Writes `self` as node `v` of the real vector `x`.
    fn scatter(self, x: &mut [f64], v: usize);
    /// Column `v` of the node matrix of `a` (symmetric, the exact real form of
    /// a Hermitian one for complex nodes), as (node, entry), ascending;
    /// `None` for real nodes of a Hermitian matrix (a factor of its real form).
    fn column(a: &Stored, v: usize) -> Option<Vec<(usize, Self)>>;
}

impl Node for f64 {
    const WIDTH: usize = 1;
    fn gather(x: &[f64], v: usize) -> Self {
        x[v]
    }
    fn scatter(self, x: &mut [f64], v: usize) {
        x[v] = self;
    }
    fn column(a: &Stored, v: usize) -> Option<Vec<(usize, Self)>> {
        let Stored::Real(a) = a else { return None };
        // Symmetric: column v is row v.
        Some(a.outer_view(v).map(|row| row.iter().map(|(j, &x)| (j, x)).collect()).unwrap_or_default())
    }
}

impl Node for Complex {
    const WIDTH: usize = 2;
    fn gather(x: &[f64], v: usize) -> Self {
        Complex::new(x[2 * v], x[2 * v + 1])
    }
    fn scatter(self, x: &mut [f64], v: usize) {
        x[2 * v] = self.re;
        x[2 * v + 1] = self.im;
    }
    fn column(a: &Stored, v: usize) -> Option<Vec<(usize, Self)>> {
        let a = match a {
            // Hermitian: column v is row v conjugated.
            Stored::Hermitian(a) => {
                return Some(a.outer_view(v).map(|row| row.iter().map(|(j, z)| (j, z.conj())).collect()).unwrap_or_default())
            }
            Stored::Real(a) => a,
        };
        // The block (j, v) is [[α, −β], [β, α]] for the entry α + iβ, and by
        // symmetry α = a[2v][2j], β = a[2v][2j + 1]: all of row 2v.
        let mut out: Vec<(usize, Complex)> = Vec::new();
        if let Some(row) = a.outer_view(2 * v) {
            for (col, &x) in row.iter() {
                let j = col / 2;
                if out.last().is_none_or(|&(last, _)| last != j) {
                    out.push((j, Complex::default()));
                }
                if let Some((_, z)) = out.last_mut() {
                    if col % 2 == 0 {
                        z.re = x;
                    } else {
                        z.im = x;
                    }
                }
            }
        }
        Some(out)
    }
}

/// The border's kept columns W and their products Wᴴ W, for one base factor.
#[derive(Debug, Clone)]
pub(super) struct Border<T> {
    /// Old index → the factor's index.
    inverse: Vec<u32>,
    keys: Vec<Key>,
    columns: Vec<SparseColumn<T>>,
    /// (Wᴴ W)_ij at i · keys.len() + j.
    gram: Vec<T>,
    /// Multiply-adds of one numeric factorization of the base.
    factorization: f64,
}

/// What one bordered solve needs besides the factor: the matrix (for the
/// freed nodes' columns), the border's nodes, and c and (d_R, g_S) of the
/// module notes, at node level.
pub(super) struct BorderedSystem<'a, T> {
    pub a: &'a Stored,
    /// Held in the base.
    pub base_held: &'a [bool],
    pub keys: Vec<Key>,
    pub c: Vec<T>,
    /// d_ρ for a freed node, g_s for a held one, in the order of `keys`.
    pub border_values: Vec<T>,
}

impl<T: Node> Border<T> {
    pub(super) fn new(numeric: &Numeric<T>) -> Self {
        let sym = &numeric.symbolic;
        let mut inverse = vec![0u32; sym.n];
        for (new, &old) in sym.perm.iter().enumerate() {
            inverse[old as usize] = new as u32;
        }
        Self { inverse, keys: Vec::new(), columns: Vec::new(), gram: Vec::new(), factorization: numeric.multiply_adds() }
    }

    /// Node x (old order) and the freed nodes' values (in the order of the
    /// freed keys) of the bordered system, or `None` when bordering would
    /// cost more multiply-adds than factoring again, or its matrix is singular.
    #[inline(never)]
    pub(super) fn solve(&mut self, numeric: &Numeric<T>, system: BorderedSystem<T>) -> Option<(Vec<T>, Vec<T>)> {
        let BorderedSystem { a, base_held, keys, c, border_values } = system;
        let sym = &numeric.symbolic;
        let k = keys.len();
        // The cost of this call beyond a plain solve: new columns, their
        // products with the others, the dense LU, and W's products with c.
        // Each freed node's column of A, read once: its rows free in the base
        // are the border column, those of other freed nodes give A_RR.
        let freed_columns: Vec<Option<Vec<(usize, T)>>> = keys
            .iter()
            .map(|&key| match key {
                Key::Freed(r) => T::column(a, r as usize).map(Some),
                Key::Held(_) => Some(None),
            })
            .collect::<Option<_>>()?;
        let entries: Vec<Vec<(usize, T)>> = keys
            .iter()
            .zip(&freed_columns)
            .map(|(&key, column)| match key {
                Key::Held(s) => vec![(s as usize, T::from_real(1.0))],
                Key::Freed(_) => column.iter().flatten().copied().filter(|&(j, _)| !base_held[j]).collect(),
            })
            .collect();
        let mut marks = vec![false; sym.supernodes()];
        let starts: Vec<Vec<usize>> = entries.iter().map(|column| column.iter().map(|&(j, _)| j).collect()).collect();
        let cached: Vec<bool> = keys.iter().map(|key| self.keys.binary_search(key).is_ok()).collect();
        if border_cost(sym, &self.inverse, &starts, &cached, &mut marks) > self.factorization {
            return None;
        }
        // The kept columns and products of this border, the new ones computed.
        let mut work = vec![T::default(); sym.n];
        let old_keys = std::mem::take(&mut self.keys);
        let mut old_columns: Vec<Option<SparseColumn<T>>> = std::mem::take(&mut self.columns).into_iter().map(Some).collect();
        let old_gram = std::mem::take(&mut self.gram);
        let old_k = old_keys.len();
        let mut origin = Vec::with_capacity(k);
        let mut columns = Vec::with_capacity(k);
        for (&key, entries) in keys.iter().zip(&entries) {
            match old_keys.binary_search(&key) {
                Ok(i) => {
                    origin.push(Some(i));
                    columns.push(old_columns[i].take()?);
                }
                Err(_) => {
                    origin.push(None);
                    columns.push(self.forward_sparse(numeric, entries, &mut marks, &mut work));
                }
            }
        }
        let mut gram = vec![T::default(); k * k];
        for j in 0..k {
            let mut scattered = false;
            for i in 0..=j {
                let value = match (origin[i], origin[j]) {
                    (Some(oi), Some(oj)) => old_gram[oi * old_k + oj],
                    _ => {
                        if !scattered {
                            for (&r, &v) in columns[j].rows.iter().zip(&columns[j].values) {
                                work[r as usize] = v;
                            }
                            scattered = true;
                        }
                        columns[i].dot(&work)
                    }
                };
                gram[i * k + j] = value;
                gram[j * k + i] = value.conj();
            }
            if scattered {
                columns[j].rows.iter().for_each(|&r| work[r as usize] = T::default());
            }
        }
        self.keys = keys;
        self.columns = columns;
        self.gram = gram;
        // The border's system.
        let mut matrix = self.gram.clone();
        let freed: Vec<(usize, u32)> =
            self.keys.iter().enumerate().filter_map(|(i, key)| matches!(key, Key::Freed(_)).then_some((i, key_node(*key)))).collect();
        for &(i, _) in &freed {
            let Some(column) = &freed_columns[i] else { continue };
            for &(j, s) in &freed {
                if let Ok(q) = column.binary_search_by_key(&(s as usize), |&(node, _)| node) {
                    // A_RR at (ρ_j, ρ_i): column ρ_i's entry in row ρ_j.
                    matrix[j * k + i] -= column[q].1;
                }
            }
        }
        let y0 = numeric.forward(&c);
        let mut rhs: Vec<T> = self.columns.iter().zip(&border_values).map(|(w, &f)| w.dot(&y0) - f).collect();
        lu_solve(&mut matrix, &mut rhs, k)?;
        let mut y = y0;
        for (w, &weight) in self.columns.iter().zip(&rhs) {
            w.subtract_from(&mut y, weight);
        }
        let x = numeric.backward(y);
        let freed_values = freed.iter().map(|&(i, _)| rhs[i]).collect();
        Some((x, freed_values))
    }

    /// L⁻¹ P b for the sparse b of `entries`, over its reach only. `work` is
    /// zero before and after.
    #[inline(never)]
    fn forward_sparse(&self, numeric: &Numeric<T>, entries: &[(usize, T)], marks: &mut [bool], work: &mut [T]) -> SparseColumn<T> {
        let sym = &numeric.symbolic;
        let reach = reach(sym, &self.inverse, entries.iter().map(|&(old, _)| old), marks);
        for &(old, v) in entries {
            work[self.inverse[old] as usize] += v;
        }
        for &s in &reach {
            numeric.forward_supernode(s, work);
        }
        let mut column = SparseColumn { rows: Vec::new(), values: Vec::new() };
        for &s in &reach {
            marks[s] = false;
            let (f, l) = sym.columns(s);
            for (j, value) in work.iter_mut().enumerate().take(l).skip(f) {
                if *value != T::default() {
                    column.rows.push(j as u32);
                    column.values.push(std::mem::take(value));
                }
            }
        }
        column
    }
}

/// The supernodes on the paths from the columns of the nodes `starts` (old
/// order) to the roots, ascending; marks them in `marks` (the caller clears them).
fn reach(sym: &Symbolic, inverse: &[u32], starts: impl Iterator<Item = usize>, marks: &mut [bool]) -> Vec<usize> {
    let mut reached = Vec::new();
    for old in starts {
        let mut s = Some(sym.column_super[inverse[old] as usize] as usize);
        while let Some(t) = s.filter(|&t| !marks[t]) {
            marks[t] = true;
            reached.push(t);
            s = sym.parent_of(t);
        }
    }
    reached.sort_unstable();
    reached
}

/// Multiply-adds of a bordered solve beyond the plain one, for border
/// columns starting at the nodes `starts` (those `cached` are kept from
/// the last call): the new columns' forward substitutions (a supernode's
/// block per supernode reached), their products with every column, the
/// products with c and the dense LU.
#[inline(never)]
fn border_cost(sym: &Symbolic, inverse: &[u32], starts: &[Vec<usize>], cached: &[bool], marks: &mut [bool]) -> f64 {
    let k = starts.len() as f64;
    let (mut cost, mut reach_total, mut new_columns) = (k.powi(3) / 3.0, 0.0, 0.0);
    for (nodes, &kept) in starts.iter().zip(cached) {
        let reached = reach(sym, inverse, nodes.iter().copied(), marks);
        for &s in &reached {
            marks[s] = false;
            let (f, l) = sym.columns(s);
            reach_total += (l - f) as f64;
            if !kept {
                cost += ((l - f) * sym.rows_of(s).len()) as f64;
            }
        }
        new_columns += if kept { 0.0 } else { 1.0 };
    }
    cost + reach_total / k.max(1.0) * (new_columns * k + 2.0 * k)
}

fn key_node(key: Key) -> u32 {
    match key {
        Key::Freed(v) | Key::Held(v) => v,
    }
}

/// Pivots of the border's LU below this fraction of its largest entry leave
/// the solve to a refactorization: a freed node whose Schur complement
/// vanishes (a Laplacian freed of its last held vertex) comes out at a few
/// 1e-14 of it, while the Schur complements of a well-posed system are of
/// the order of 1 / (P⁻¹)_ρρ, within a few powers of ten of the largest entry.
const SMALLEST_PIVOT: f64 = 1e-10;

/// Solves the k × k system `matrix` (row-major) x = `rhs` in place by LU
/// with partial pivoting; `None` if a pivot is below [`SMALLEST_PIVOT`] of
/// the matrix's largest entry.
#[inline(never)]
fn lu_solve<T: Scalar>(matrix: &mut [T], rhs: &mut [T], k: usize) -> Option<()> {
    let scale = matrix.iter().fold(0.0f64, |m, v| m.max(v.norm_sqr())).sqrt();
    for p in 0..k {
        let (pivot_row, pivot) = (p..k).map(|i| (i, matrix[i * k + p].norm_sqr())).fold((p, -1.0), |b, c| if c.1 > b.1 { c } else { b });
        if !(pivot.sqrt() > SMALLEST_PIVOT * scale) {
            return None;
        }
        if pivot_row != p {
            for j in 0..k {
                matrix.swap(p * k + j, pivot_row * k + j);
            }
            rhs.swap(p, pivot_row);
        }
        let d = matrix[p * k + p];
        let inverse = d.conj() * (1.0 / d.norm_sqr());
        for i in p + 1..k {
            let factor = matrix[i * k + p] * inverse;
            if factor == T::default() {
                continue;
            }
            for j in p + 1..k {
                let u = matrix[p * k + j];
                matrix[i * k + j] -= factor * u;
            }
            let r = rhs[p];
            rhs[i] -= factor * r;
        }
    }
    for p in (0..k).rev() {
        let mut sum = rhs[p];
        for j in p + 1..k {
            sum -= matrix[p * k + j] * rhs[j];
        }
        let d = matrix[p * k + p];
        rhs[p] = sum * d.conj() * (1.0 / d.norm_sqr());
    }
    Some(())
}
