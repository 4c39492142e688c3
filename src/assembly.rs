//! Sparsity patterns of per-face blocks, built once per mesh, and the
//! scatter-add assembly of Σ_f (local n_f × n_f block) into a global CSR matrix.
//!
//! A block pattern maps every face corner to a global index (a vertex for the
//! Laplacian, an edge for star1). Row r holds every index that shares a face
//! with r. For each face, `slots` records where each entry (i, j) of its block
//! lands in the CSR value array, so re-assembly (a new λ, moved vertices) is a
//! single pass of additions.

use crate::mesh::bucket;
use crate::sparse::{csr_from_parts, Csr, Scalar};
use sprs::CsMatI;

/// The CSR pattern and per-face scatter slots for blocks indexed by `items`.
#[derive(Debug, Clone)]
pub struct BlockPattern {
    size: usize,
    indptr: Vec<u32>,
    indices: Vec<u32>,
    slots: Vec<u32>,
}

impl BlockPattern {
    /// Pattern for `size` global indices; face f's corners are
    /// `items[face_offsets[f]..face_offsets[f + 1]]`.
    pub fn new(size: usize, face_offsets: &[u32], items: &[u32]) -> Self {
        let corner_face = {
            let mut cf = vec![0u32; items.len()];
            for (f, w) in face_offsets.windows(2).enumerate() {
                cf[w[0] as usize..w[1] as usize].fill(f as u32);
            }
            cf
        };
        // Corners of each global index.
        let (start, corners) = bucket(items, size);
        // Each face's items, sorted once: the row of an index that lies on a
        // single face is that list (a large polygon's rows would otherwise
        // each sort n_f items again).
        let mut sorted_items = items.to_vec();
        for w in face_offsets.windows(2) {
            sorted_items[w[0] as usize..w[1] as usize].sort_unstable();
        }
        let mut indptr = Vec::with_capacity(size + 1);
        indptr.push(0u32);
        let mut indices: Vec<u32> = Vec::with_capacity(items.len() * 3);
        for r in 0..size {
            let row_start = indices.len();
            let row_corners = &corners[start[r] as usize..start[r + 1] as usize];
            for &c in row_corners {
                let f = corner_face[c as usize] as usize;
                indices.extend_from_slice(&sorted_items[face_offsets[f] as usize..face_offsets[f + 1] as usize]);
            }
            let row = &mut indices[row_start..];
            if row_corners.len() > 1 {
                row.sort_unstable();
            }
            let mut kept = 0;
            for k in 0..row.len() {
                if k == 0 || row[k] != row[kept - 1] {
                    row[kept] = row[k];
                    kept += 1;
                }
            }
            indices.truncate(row_start + kept);
            indptr.push(indices.len() as u32);
        }
        let block_len: usize = face_offsets.windows(2).map(|w| ((w[1] - w[0]) as usize).pow(2)).sum();
        let mut slots = vec![0u32; block_len];
        let mut order: Vec<usize> = Vec::new();
        let mut cursor = 0;
        for w in face_offsets.windows(2) {
            let face = &items[w[0] as usize..w[1] as usize];
            let n = face.len();
            // The face's corners by ascending item: each row is then matched
            // in one merge walk, O(n_f + row length), where a search per
            // entry would cost O(n_f² log n_f) on a large polygon.
            order.clear();
            order.extend(0..n);
            order.sort_unstable_by_key(|&i| face[i]);
            for (i, &r) in face.iter().enumerate() {
                let (s, e) = (indptr[r as usize] as usize, indptr[r as usize + 1] as usize);
                let row = &indices[s..e];
                let mut k = 0;
                for &j in &order {
                    while row[k] < face[j] {
                        k += 1;
                    }
                    slots[cursor + i * n + j] = (s + k) as u32;
                }
            }
            cursor += n * n;
        }
        Self { size, indptr, indices, slots }
    }

    /// The pattern of 2×2 blocks that this pattern's entries become when
    /// each index i is split into 2i and 2i + 1 (a vector per vertex), for
    /// face blocks of 2n_f × 2n_f (row and column 2j + a for corner j,
    /// component a): the same pattern as [`BlockPattern::new`] on the
    /// doubled items, without sorting any row again. `face_offsets` and
    /// `items` are the ones this pattern was built with.
    pub fn doubled(&self, face_offsets: &[u32], items: &[u32]) -> Self {
        let rows = self.indptr.len() - 1;
        let mut indptr = Vec::with_capacity(2 * rows + 1);
        let mut indices = Vec::with_capacity(4 * self.indices.len());
        indptr.push(0u32);
        for r in 0..rows {
            let row = &self.indices[self.indptr[r] as usize..self.indptr[r + 1] as usize];
            for _ in 0..2 {
                indices.extend(row.iter().flat_map(|&c| [2 * c, 2 * c + 1]));
                indptr.push(indices.len() as u32);
            }
        }
        let mut slots = Vec::with_capacity(4 * self.slots.len());
        let mut cursor = 0;
        for w in face_offsets.windows(2) {
            let n = (w[1] - w[0]) as usize;
            let face_slots = &self.slots[cursor..cursor + n * n];
            for j in 0..n {
                let r = items[w[0] as usize + j] as usize;
                for a in 0..2 {
                    for k in 0..n {
                        // Entry (j, k) sits at position p of scalar row r (corner
                        // j's index); its block takes positions 2p, 2p + 1 of
                        // rows 2r and 2r + 1.
                        let p = face_slots[j * n + k] - self.indptr[r];
                        let start = indptr[2 * r + a];
                        slots.extend([start + 2 * p, start + 2 * p + 1]);
                    }
                }
            }
            cursor += n * n;
        }
        Self { size: 2 * self.size, indptr, indices, slots }
    }

    /// Σ_f block_f scattered into a `size × size` CSR matrix. `block(f, out)`
    /// writes face f's row-major n_f × n_f block into `out`.
    pub fn assemble(&self, face_offsets: &[u32], block: impl FnMut(usize, &mut [f64])) -> Csr {
        self.assemble_entries(face_offsets, block)
    }

    /// [`BlockPattern::assemble`] with entries of any scalar type (complex
    /// ones for operators in complex form).
    pub fn assemble_entries<T: Scalar>(&self, face_offsets: &[u32], mut block: impl FnMut(usize, &mut [T])) -> CsMatI<T, u32> {
        let mut values = vec![T::default(); self.indices.len()];
        let mut local = Vec::new();
        let mut cursor = 0usize;
        for (f, w) in face_offsets.windows(2).enumerate() {
            let n = (w[1] - w[0]) as usize;
            local.clear();
            local.resize(n * n, T::default());
            block(f, &mut local);
            let slots = &self.slots[cursor..cursor + n * n];
            for (&slot, &v) in slots.iter().zip(&local) {
                values[slot as usize] += v;
            }
            cursor += n * n;
        }
        csr_from_parts((self.size, self.size), self.indptr.clone(), self.indices.clone(), values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Faces of three to eleven corners, with shared and boundary vertices.
    fn mixed_faces() -> (usize, Vec<u32>, Vec<u32>) {
        let faces: [&[u32]; 5] = [&[0, 1, 5, 4], &[1, 2, 6, 5], &[2, 3, 7], &[3, 8, 9, 10, 11, 12, 13, 14, 15, 16, 7], &[4, 5, 17]];
        let mut offsets = vec![0u32];
        let mut items = Vec::new();
        for face in faces {
            items.extend_from_slice(face);
            offsets.push(items.len() as u32);
        }
        (18, offsets, items)
    }

    #[test]
    fn doubling_a_pattern_matches_building_it_on_the_doubled_items() {
        let (size, offsets, items) = mixed_faces();
        let scalar = BlockPattern::new(size, &offsets, &items);
        let doubled_offsets: Vec<u32> = offsets.iter().map(|&o| 2 * o).collect();
        let doubled_items: Vec<u32> = items.iter().flat_map(|&v| [2 * v, 2 * v + 1]).collect();
        let expected = BlockPattern::new(2 * size, &doubled_offsets, &doubled_items);
        let doubled = scalar.doubled(&offsets, &items);
        assert_eq!(doubled.size, expected.size);
        assert_eq!(doubled.indptr, expected.indptr);
        assert_eq!(doubled.indices, expected.indices);
        assert_eq!(doubled.slots, expected.slots);
    }
}
