//! The face-connected components of a mesh as meshes of their own, so that
//! applications whose problems are posed per component (an eigenvector, a
//! constant of integration, a distance that cannot cross between pieces)
//! solve each piece by itself and leave isolated vertices out.

use super::PolyMesh;

/// `(vertex, datum)` pairs: constraints, sources, boundary values.
pub type VertexData<T> = Vec<(usize, T)>;

/// One face-connected component: its mesh and where its elements sit in the
/// whole mesh.
#[derive(Debug, Clone)]
pub struct Component {
    /// `vertices[i]` is the whole mesh's index of local vertex i.
    pub vertices: Vec<u32>,
    /// `faces[f]` is the whole mesh's index of local face f.
    pub faces: Vec<u32>,
    /// The component's own mesh; `None` when it is the whole mesh (one
    /// component, no isolated vertex), which is then not copied.
    mesh: Option<PolyMesh>,
}

impl Component {
    /// The component's mesh (`whole` when the component is the whole mesh).
    pub fn mesh<'a>(&'a self, whole: &'a PolyMesh) -> &'a PolyMesh {
        self.mesh.as_ref().unwrap_or(whole)
    }
}

/// A mesh split into its face-connected components (faces sharing a vertex
/// are connected); vertices in no face belong to none.
#[derive(Debug, Clone)]
pub struct Components {
    parts: Vec<Component>,
    /// Per vertex of the whole mesh: (component, local index), `None` if isolated.
    slots: Vec<Option<(u32, u32)>>,
}

impl Components {
    /// Splits `mesh`. A connected mesh without isolated vertices is its own
    /// single component and is not copied.
    pub fn new(mesh: &PolyMesh) -> Self {
        let topo = mesh.topology();
        let nv = mesh.vertex_count();
        let isolated = (0..nv).any(|v| topo.vertex_corners(v).is_empty());
        if topo.component_count() == 1 && !isolated {
            let all = |n: usize| (0..n as u32).collect::<Vec<_>>();
            let slots = (0..nv as u32).map(|v| Some((0, v))).collect();
            return Self { parts: vec![Component { vertices: all(nv), faces: all(mesh.face_count()), mesh: None }], slots };
        }
        // Topology labels every vertex; renumber the labels that have faces.
        let labels = topo.vertex_components();
        let mut part_of_label = vec![u32::MAX; topo.component_count()];
        let mut parts: Vec<Component> = Vec::new();
        let mut slots = vec![None; nv];
        for f in 0..mesh.face_count() {
            let label = labels[mesh.face(f)[0] as usize] as usize;
            if part_of_label[label] == u32::MAX {
                part_of_label[label] = parts.len() as u32;
                parts.push(Component { vertices: Vec::new(), faces: Vec::new(), mesh: None });
            }
            let p = part_of_label[label];
            let part = &mut parts[p as usize];
            part.faces.push(f as u32);
            for &v in mesh.face(f) {
                if slots[v as usize].is_none() {
                    slots[v as usize] = Some((p, part.vertices.len() as u32));
                    part.vertices.push(v);
                }
            }
        }
        for part in &mut parts {
            let positions = part.vertices.iter().map(|&v| mesh.positions()[v as usize]).collect();
            let sizes: Vec<u32> = part.faces.iter().map(|&f| mesh.face_degree(f as usize) as u32).collect();
            let ids: Vec<u32> = part
                .faces
                .iter()
                .flat_map(|&f| mesh.face(f as usize).iter())
                .map(|&v| slots[v as usize].map_or(u32::MAX, |(_, i)| i))
                .collect();
            // The faces and vertices come from a valid mesh, so this cannot fail.
            part.mesh = PolyMesh::from_flat_vectors(positions, &sizes, ids).ok();
        }
        Self { parts, slots }
    }

    /// The components, in the order of their first face.
    pub fn parts(&self) -> &[Component] {
        &self.parts
    }

    /// Number of face-connected components.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// True for a mesh without faces (never, for a valid [`PolyMesh`]).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// True when the one component is the whole mesh.
    pub fn is_whole(&self) -> bool {
        self.parts.len() == 1 && self.parts[0].mesh.is_none()
    }

    /// The component and local index of vertex `v`, `None` for an isolated vertex.
    pub fn slot(&self, v: usize) -> Option<(usize, usize)> {
        self.slots.get(v).copied().flatten().map(|(p, i)| (p as usize, i as usize))
    }

    /// Sorts `(vertex, datum)` pairs of the whole mesh by component, with
    /// each vertex given by its local index: `per_part[p]` holds component
    /// p's pairs, and the pairs at vertices in no face (or out of range) come
    /// back separately, in their order.
    pub fn distribute<T>(&self, items: impl IntoIterator<Item = (usize, T)>) -> (Vec<VertexData<T>>, VertexData<T>) {
        let mut per_part: Vec<Vec<(usize, T)>> = (0..self.parts.len()).map(|_| Vec::new()).collect();
        let mut outside = Vec::new();
        for (v, datum) in items {
            match self.slot(v) {
                Some((p, local)) => per_part[p].push((local, datum)),
                None => outside.push((v, datum)),
            }
        }
        (per_part, outside)
    }

    /// Per-vertex values of the whole mesh from one problem per component:
    /// `solve(component mesh, its share of per_part)` where the share is not
    /// empty, `unreached` on every vertex of a component whose share is
    /// empty, and `isolated` at vertices in no face.
    pub fn solve_each<G, T: Clone>(
        &self,
        whole: &PolyMesh,
        per_part: &[Vec<(usize, G)>],
        unreached: T,
        isolated: T,
        mut solve: impl FnMut(&PolyMesh, &[(usize, G)]) -> crate::Result<Vec<T>>,
    ) -> crate::Result<Vec<T>> {
        let values = self
            .parts
            .iter()
            .zip(per_part)
            .map(|(c, given)| {
                let part = c.mesh(whole);
                if given.is_empty() {
                    Ok(vec![unreached.clone(); part.vertex_count()])
                } else {
                    solve(part, given)
                }
            })
            .collect::<crate::Result<Vec<_>>>()?;
        Ok(self.scatter_vertices(&values, isolated))
    }

    /// Per-vertex values of the whole mesh from per-component values
    /// (`per_part[p][i]` for local vertex i of component p); `isolated` where
    /// a vertex is in no face.
    pub fn scatter_vertices<T: Clone>(&self, per_part: &[Vec<T>], isolated: T) -> Vec<T> {
        self.slots.iter().map(|slot| slot.map_or_else(|| isolated.clone(), |(p, i)| per_part[p as usize][i as usize].clone())).collect()
    }

    /// Per-face values of the whole mesh from per-component values.
    pub fn scatter_faces<T: Clone + Default>(&self, per_part: &[Vec<T>]) -> Vec<T> {
        let count = self.parts.iter().map(|p| p.faces.len()).sum();
        let mut out = vec![T::default(); count];
        for (part, values) in self.parts.iter().zip(per_part) {
            for (&f, value) in part.faces.iter().zip(values) {
                out[f as usize] = value.clone();
            }
        }
        out
    }
}

impl PolyMesh {
    /// The face-connected components as meshes of their own, with index maps.
    pub fn components(&self) -> Components {
        Components::new(self)
    }
}
