//! The symbolic analysis of a sparse Cholesky factorization: a fill-reducing
//! ordering, postordered along the elimination tree, the column counts of L,
//! and its relaxed supernodes with their row structures (Liu, Ng & Peyton
//! 1993; Ashcraft & Grimes 1989; as in CHOLMOD's supernodal analysis).

use super::NONE;
use crate::solve::ordering::nested_dissection;
use crate::sparse::Csr;

/// Supernodes of this many columns or fewer are always merged with their
/// parent; wider ones while the explicit zeros stay below the fraction of
/// [`RELAXED_ZEROS`] for their width (CHOLMOD's defaults).
const RELAXED_COLUMNS: [usize; 3] = [4, 16, 48];
const RELAXED_ZEROS: [f64; 3] = [0.8, 0.1, 0.05];

/// What the numeric factorization needs, computed once per pattern.
#[derive(Debug, Clone)]
pub(super) struct Symbolic {
    pub n: usize,
    /// New index → old index.
    pub perm: Vec<u32>,
    /// Column j of the lower triangle of C = P A Pᵀ (rows ≥ j, the diagonal
    /// included when stored): rows `lower_rows[lower_offsets[j]..]`, values
    /// read from `a.data()[lower_source[..]]`.
    pub lower_offsets: Vec<u32>,
    pub lower_rows: Vec<u32>,
    pub lower_source: Vec<u32>,
    /// Supernode s holds the columns `first[s]..first[s + 1]`.
    pub first: Vec<u32>,
    /// The supernode of each column.
    pub column_super: Vec<u32>,
    /// Rows of supernode s (its own columns first, then the rows below,
    /// ascending): `rows[row_offsets[s]..row_offsets[s + 1]]`.
    pub row_offsets: Vec<usize>,
    pub rows: Vec<u32>,
    /// Supernode s is a dense column-major block of rows × columns at `value_offsets[s]`.
    pub value_offsets: Vec<usize>,
}

impl Symbolic {
    pub fn of(a: &Csr) -> Self {
        let n = a.rows();
        let order = nested_dissection(a);
        // Postordering the elimination tree keeps the fill and makes every supernode contiguous.
        let parent = elimination_tree(a, &order, &inverse_of(&order));
        let post = postorder(&parent);
        let perm: Vec<u32> = post.iter().map(|&k| order[k as usize]).collect();
        let inverse = inverse_of(&perm);
        let parent = postordered_tree(&parent, &post);
        let counts = column_counts(a, &perm, &inverse, &parent);
        let first = relaxed_supernodes(&parent, &counts);
        let mut column_super = vec![0u32; n];
        for s in 0..first.len() - 1 {
            for j in first[s]..first[s + 1] {
                column_super[j as usize] = s as u32;
            }
        }
        let (lower_offsets, lower_rows, lower_source) = lower_triangle(a, &perm, &inverse);
        let mut symbolic = Self {
            n,
            perm,
            lower_offsets,
            lower_rows,
            lower_source,
            first,
            column_super,
            row_offsets: Vec::new(),
            rows: Vec::new(),
            value_offsets: Vec::new(),
        };
        symbolic.row_structures(&parent);
        symbolic
    }

    pub fn supernodes(&self) -> usize {
        self.first.len() - 1
    }

    /// Stored values of a factor on this analysis: all supernodes' blocks.
    pub fn value_count(&self) -> usize {
        self.value_offsets[self.supernodes()]
    }

    pub fn columns(&self, s: usize) -> (usize, usize) {
        (self.first[s] as usize, self.first[s + 1] as usize)
    }

    pub fn rows_of(&self, s: usize) -> &[u32] {
        &self.rows[self.row_offsets[s]..self.row_offsets[s + 1]]
    }

    /// The supernode holding the first row below supernode s's columns (its
    /// parent in the supernodal elimination tree), `None` at a root.
    pub fn parent_of(&self, s: usize) -> Option<usize> {
        let (f, l) = self.columns(s);
        self.rows_of(s).get(l - f).map(|&r| self.column_super[r as usize] as usize)
    }

    /// The row structure of each supernode: its columns, the rows below of
    /// its columns of C, and the rows below of its children.
    fn row_structures(&mut self, parent: &[u32]) {
        let ns = self.supernodes();
        let mut children: Vec<Vec<u32>> = vec![Vec::new(); ns];
        let mut mark = vec![NONE; self.n];
        self.row_offsets = Vec::with_capacity(ns + 1);
        self.row_offsets.push(0);
        self.value_offsets = Vec::with_capacity(ns + 1);
        self.value_offsets.push(0);
        let mut below = Vec::new();
        for s in 0..ns {
            let (f, l) = self.columns(s);
            below.clear();
            let mut add = |i: u32, below: &mut Vec<u32>| {
                if i as usize >= l && mark[i as usize] != s as u32 {
                    mark[i as usize] = s as u32;
                    below.push(i);
                }
            };
            for j in f..l {
                for q in self.lower_offsets[j] as usize..self.lower_offsets[j + 1] as usize {
                    add(self.lower_rows[q], &mut below);
                }
            }
            for &c in &children[s] {
                let c = c as usize;
                let (_, cl) = self.columns(c);
                let start = self.row_offsets[c] + (cl - self.first[c] as usize);
                for q in start..self.row_offsets[c + 1] {
                    add(self.rows[q], &mut below);
                }
            }
            below.sort_unstable();
            self.rows.extend(f as u32..l as u32);
            self.rows.extend_from_slice(&below);
            self.row_offsets.push(self.rows.len());
            let height = l - f + below.len();
            self.value_offsets.push(self.value_offsets[s] + height * (l - f));
            let p = parent[l - 1];
            if p != NONE {
                children[self.column_super[p as usize] as usize].push(s as u32);
            }
        }
    }
}

/// Row `perm[k]` of A in the new numbering, as (new column, position in `a.data()`).
fn permuted_row<'a>(a: &'a Csr, inverse: &'a [u32], old_row: usize) -> impl Iterator<Item = (u32, u32)> + 'a {
    let indptr = a.indptr();
    let indptr = indptr.raw_storage();
    (indptr[old_row]..indptr[old_row + 1]).map(move |p| (inverse[a.indices()[p as usize] as usize], p))
}

fn inverse_of(perm: &[u32]) -> Vec<u32> {
    let mut inverse = vec![0u32; perm.len()];
    for (new, &old) in perm.iter().enumerate() {
        inverse[old as usize] = new as u32;
    }
    inverse
}

/// The elimination tree of P A Pᵀ (`NONE` at roots): Liu's algorithm with path compression.
fn elimination_tree(a: &Csr, perm: &[u32], inverse: &[u32]) -> Vec<u32> {
    let n = perm.len();
    let (mut parent, mut ancestor) = (vec![NONE; n], vec![NONE; n]);
    for (k, &old) in perm.iter().enumerate() {
        for (j, _) in permuted_row(a, inverse, old as usize) {
            let mut i = j;
            while i != NONE && (i as usize) < k {
                let next = ancestor[i as usize];
                ancestor[i as usize] = k as u32;
                if next == NONE {
                    parent[i as usize] = k as u32;
                }
                i = next;
            }
        }
    }
    parent
}

/// The elimination tree after the postorder `post` of the tree `parent`
/// (new index → old): a postorder is an equivalent ordering (Liu 1990), so
/// the tree of the postordered matrix is the same tree, relabelled, and need
/// not be computed again.
fn postordered_tree(parent: &[u32], post: &[u32]) -> Vec<u32> {
    let relabel = inverse_of(post);
    post.iter().map(|&k| parent[k as usize]).map(|p| if p == NONE { NONE } else { relabel[p as usize] }).collect()
}

/// A postorder of the forest `parent` (children before parents, each subtree contiguous).
fn postorder(parent: &[u32]) -> Vec<u32> {
    let n = parent.len();
    let (mut head, mut next) = (vec![NONE; n], vec![NONE; n]);
    // Children pushed in reverse so each list runs in increasing order.
    for j in (0..n).rev() {
        if parent[j] != NONE {
            next[j] = head[parent[j] as usize];
            head[parent[j] as usize] = j as u32;
        }
    }
    let mut order = Vec::with_capacity(n);
    let mut stack = Vec::new();
    for root in (0..n).filter(|&j| parent[j] == NONE) {
        stack.push(root as u32);
        while let Some(&top) = stack.last() {
            let child = head[top as usize];
            if child == NONE {
                stack.pop();
                order.push(top);
            } else {
                head[top as usize] = next[child as usize];
                stack.push(child);
            }
        }
    }
    order
}

/// Entries of each column of L (the diagonal included), in O(nnz(C) α(n))
/// (Gilbert, Ng & Peyton 1994; Davis 2006, §4.5). Row i of L is the
/// subtree of the tree spanned by the paths from the entries C_ij (j < i)
/// up to i. In a postordered tree, j is a leaf of that subtree exactly when
/// its first descendant comes after the previous leaf's; each leaf adds one
/// to its column, and one is taken back at the least common ancestor of
/// consecutive leaves (the root of the previous leaf's set, the sets joined
/// to their parents as the columns are passed, paths compressed), where
/// two paths merge. A column's count is then its subtree's sum of these
/// differences, each child's path counted once less at its parent.
fn column_counts(a: &Csr, perm: &[u32], inverse: &[u32], parent: &[u32]) -> Vec<usize> {
    let n = perm.len();
    // The tree is postordered: j's subtree is first[j]..=j, and a leaf's count starts at its diagonal.
    let mut first = vec![NONE; n];
    let mut delta = vec![0i64; n];
    for k in 0..n {
        if first[k] == NONE {
            delta[k] = 1;
        }
        let mut j = k as u32;
        while j != NONE && first[j as usize] == NONE {
            first[j as usize] = k as u32;
            j = parent[j as usize];
        }
    }
    let mut ancestor: Vec<u32> = (0..n as u32).collect();
    // Per row i: the first descendant of its last leaf, and that leaf.
    let (mut max_first, mut previous_leaf) = (vec![NONE; n], vec![NONE; n]);
    for j in 0..n {
        if parent[j] != NONE {
            delta[parent[j] as usize] -= 1;
        }
        for (i, _) in permuted_row(a, inverse, perm[j] as usize) {
            let i = i as usize;
            if i <= j || (max_first[i] != NONE && first[j] <= max_first[i]) {
                continue;
            }
            max_first[i] = first[j];
            delta[j] += 1;
            let previous = std::mem::replace(&mut previous_leaf[i], j as u32);
            if previous != NONE {
                let mut root = previous;
                while ancestor[root as usize] != root {
                    root = ancestor[root as usize];
                }
                let mut step = previous;
                while step != root {
                    step = std::mem::replace(&mut ancestor[step as usize], root);
                }
                delta[root as usize] -= 1;
            }
        }
        if parent[j] != NONE {
            ancestor[j] = parent[j];
        }
    }
    // Parents come after their children: one ascending pass sums the subtrees.
    for j in 0..n {
        if parent[j] != NONE {
            delta[parent[j] as usize] += delta[j];
        }
    }
    delta.into_iter().map(|d| d as usize).collect()
}

/// Fundamental supernodes (a column joins its child's supernode when it is
/// that column's parent and its structure is the child's less one row),
/// then merged child into parent along contiguous chains while the explicit
/// zeros this adds stay small. Returns the first column of each supernode and n.
fn relaxed_supernodes(parent: &[u32], counts: &[usize]) -> Vec<u32> {
    let n = parent.len();
    let mut first: Vec<usize> = Vec::new();
    for j in 0..n {
        if j == 0 || !(parent[j - 1] == j as u32 && counts[j] + 1 == counts[j - 1]) {
            first.push(j);
        }
    }
    let nf = first.len();
    first.push(n);
    let mut column_super = vec![0usize; n];
    for s in 0..nf {
        column_super[first[s]..first[s + 1]].fill(s);
    }
    // Per fundamental supernode: its current first column, width, height (rows
    // of its first column) and explicit zeros; merged ones are marked dead.
    let mut start: Vec<usize> = first[..nf].to_vec();
    let mut width: Vec<usize> = (0..nf).map(|s| first[s + 1] - first[s]).collect();
    let mut height: Vec<usize> = (0..nf).map(|s| counts[first[s]]).collect();
    let mut zeros = vec![0usize; nf];
    let mut alive = vec![true; nf];
    for s in 0..nf {
        let last = first[s + 1] - 1;
        if parent[last] == NONE {
            continue;
        }
        let p = column_super[parent[last] as usize];
        if start[p] != last + 1 {
            continue;
        }
        let columns = width[s] + width[p];
        let rows = width[s] + height[p];
        let added = width[s] * (rows - height[s]);
        let z = zeros[s] + zeros[p] + added;
        let entries = columns * rows - columns * (columns - 1) / 2;
        let fraction = z as f64 / entries as f64;
        let merge = columns <= RELAXED_COLUMNS[0]
            || (columns <= RELAXED_COLUMNS[1] && fraction < RELAXED_ZEROS[0])
            || (columns <= RELAXED_COLUMNS[2] && fraction < RELAXED_ZEROS[1])
            || fraction < RELAXED_ZEROS[2];
        if merge {
            start[p] = start[s];
            width[p] = columns;
            height[p] = rows;
            zeros[p] = z;
            alive[s] = false;
        }
    }
    let mut result: Vec<u32> = (0..nf).filter(|&s| alive[s]).map(|s| start[s] as u32).collect();
    result.push(n as u32);
    result
}

/// The lower triangle of P A Pᵀ by columns, with each entry's position in `a.data()`.
fn lower_triangle(a: &Csr, perm: &[u32], inverse: &[u32]) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let n = perm.len();
    let mut offsets = Vec::with_capacity(n + 1);
    let (mut rows, mut source) = (Vec::with_capacity(a.nnz() / 2 + n), Vec::with_capacity(a.nnz() / 2 + n));
    offsets.push(0);
    for (k, &old) in perm.iter().enumerate() {
        // Column k of the lower triangle is row perm[k] of A at new indices ≥ k (A is symmetric).
        for (j, p) in permuted_row(a, inverse, old as usize) {
            if j as usize >= k {
                rows.push(j);
                source.push(p);
            }
        }
        offsets.push(rows.len() as u32);
    }
    (offsets, rows, source)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pattern of a k × k grid with its diagonals (a quad mesh's
    /// Laplacian), a few long-range couplings and one isolated vertex (a
    /// forest of two trees).
    fn grid_pattern(k: usize) -> Csr {
        let n = k * k + 1;
        let mut triplets = Vec::new();
        for i in 0..k {
            for j in 0..k {
                let v = i * k + j;
                for (di, dj) in [(0, 1), (1, -1), (1, 0), (1, 1)] {
                    let (a, b) = (i as i64 + di, j as i64 + dj);
                    if a >= 0 && b >= 0 && (a as usize) < k && (b as usize) < k {
                        let w = a as usize * k + b as usize;
                        triplets.extend([(v, w, -1.0), (w, v, -1.0)]);
                    }
                }
            }
        }
        for (v, w) in [(0, k * k - 1), (3, 5 * k + 7), (k + 2, 3 * k)] {
            let (v, w) = (v % (k * k), w % (k * k));
            triplets.extend([(v, w, -0.5), (w, v, -0.5)]);
        }
        triplets.extend((0..n).map(|v| (v, v, 20.0)));
        let mut matrix = sprs::TriMatI::<f64, u32>::new((n, n));
        for (i, j, v) in triplets {
            matrix.add_triplet(i, j, v);
        }
        matrix.to_csr()
    }

    /// Column counts of L by walking every row subtree (O(nnz(L))): the definition.
    fn counts_by_row_subtrees(a: &Csr, perm: &[u32], inverse: &[u32], parent: &[u32]) -> Vec<usize> {
        let n = perm.len();
        let mut counts = vec![1usize; n];
        let mut flag = vec![NONE; n];
        for k in 0..n {
            flag[k] = k as u32;
            for (j, _) in permuted_row(a, inverse, perm[k] as usize) {
                let mut i = j;
                while (i as usize) < k && flag[i as usize] != k as u32 {
                    flag[i as usize] = k as u32;
                    counts[i as usize] += 1;
                    i = parent[i as usize];
                }
            }
        }
        counts
    }

    #[test]
    fn column_counts_are_those_of_the_row_subtrees() {
        for k in [1, 3, 12, 30] {
            let a = grid_pattern(k);
            // The fill-reducing order, and the natural one (long paths, wide row subtrees).
            for order in [nested_dissection(&a), (0..a.rows() as u32).collect()] {
                let parent = elimination_tree(&a, &order, &inverse_of(&order));
                let post = postorder(&parent);
                let perm: Vec<u32> = post.iter().map(|&q| order[q as usize]).collect();
                let inverse = inverse_of(&perm);
                let parent = postordered_tree(&parent, &post);
                let counts = column_counts(&a, &perm, &inverse, &parent);
                assert_eq!(counts, counts_by_row_subtrees(&a, &perm, &inverse, &parent), "{k} × {k} grid");
                assert!(k < 3 || counts.iter().sum::<usize>() > a.rows(), "a grid has fill");
            }
        }
    }

    #[test]
    fn the_postordered_tree_is_the_elimination_tree_of_the_postordered_matrix() {
        for k in [3, 12, 30] {
            let a = grid_pattern(k);
            let order = nested_dissection(&a);
            let parent = elimination_tree(&a, &order, &inverse_of(&order));
            let post = postorder(&parent);
            let perm: Vec<u32> = post.iter().map(|&q| order[q as usize]).collect();
            let recomputed = elimination_tree(&a, &perm, &inverse_of(&perm));
            assert_eq!(postordered_tree(&parent, &post), recomputed, "{k} × {k} grid");
            // A postorder numbers every parent after its children.
            assert!(recomputed.iter().enumerate().all(|(j, &p)| p == NONE || p as usize > j));
            assert_eq!(recomputed.iter().filter(|&&p| p == NONE).count(), 2, "two trees: the grid and the isolated vertex");
        }
    }
}
