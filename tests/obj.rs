//! The OBJ reader: every malformed case names its line; every quirky form loads;
//! every mesh in meshes/ (copied from ../shared/meshes) loads.

mod common;

use polyddg::{read_obj, write_obj, Error, ObjError, ObjErrorKind};

fn obj_error(text: &str) -> ObjError {
    match read_obj(text) {
        Err(Error::Obj(e)) => e,
        other => panic!("expected an OBJ error, got {other:?}"),
    }
}

const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#[test]
fn index_past_the_defined_vertices() {
    let text = format!("{SQUARE}f 1 2 5\n");
    let e = obj_error(&text);
    assert_eq!(e, ObjError { line: 5, kind: ObjErrorKind::IndexOutOfRange { index: 5, count: 4 } });
    assert_eq!(e.to_string(), "line 5: face refers to vertex 5, but only 4 vertices are defined");
}

#[test]
fn negative_index_before_the_first_vertex() {
    let e = obj_error(&format!("{SQUARE}f -1 -2 -5\n"));
    assert_eq!((e.line, e.kind), (5, ObjErrorKind::IndexOutOfRange { index: -5, count: 4 }));
}

#[test]
fn zero_index() {
    let e = obj_error(&format!("{SQUARE}\n\nf 0 1 2\n"));
    assert_eq!((e.line, e.kind.clone()), (7, ObjErrorKind::ZeroIndex));
    assert!(e.to_string().contains("line 7") && e.to_string().contains("start at 1"));
}

#[test]
fn face_with_two_vertices() {
    let e = obj_error(&format!("{SQUARE}f 1 2\n"));
    assert_eq!((e.line, e.kind), (5, ObjErrorKind::FaceTooSmall(2)));
}

#[test]
fn face_repeating_a_vertex() {
    let e = obj_error(&format!("{SQUARE}f 1 2 3 2\n"));
    assert_eq!((e.line, e.kind), (5, ObjErrorKind::RepeatedVertex(2)));
    assert_eq!(obj_error(&format!("{SQUARE}f 1 2 -4\n")).kind, ObjErrorKind::RepeatedVertex(1));
}

#[test]
fn bad_numbers_and_coordinates() {
    assert_eq!(obj_error("v 0 0 0\nv 1 x 0\n"), ObjError { line: 2, kind: ObjErrorKind::BadNumber("x".into()) });
    assert_eq!(obj_error("v 0 0\n"), ObjError { line: 1, kind: ObjErrorKind::TooFewCoordinates(2) });
    assert_eq!(obj_error("# c\nv 0 nan 0\n"), ObjError { line: 2, kind: ObjErrorKind::NonFiniteCoordinate("nan".into()) });
    assert_eq!(obj_error("v inf 0 0\n").kind, ObjErrorKind::NonFiniteCoordinate("inf".into()));
    assert_eq!(obj_error("v 1e999 0 0\n").kind, ObjErrorKind::NonFiniteCoordinate("1e999".into()));
}

#[test]
fn bad_corners() {
    for corner in ["a", "1/x", "1/2/3/4", "1//", "/1", ""] {
        let text = format!("{SQUARE}f 1 2 {corner}/\n");
        let e = obj_error(&text);
        assert_eq!(e.line, 5, "{corner}");
        assert!(matches!(e.kind, ObjErrorKind::BadCorner(_)), "{corner}: {e}");
    }
}

#[test]
fn no_faces() {
    assert_eq!(read_obj(SQUARE).unwrap_err().to_string(), "the mesh has no faces");
    assert_eq!(read_obj("").unwrap_err().to_string(), "the mesh has no faces");
}

#[test]
fn errors_name_the_first_line_of_a_continued_record() {
    let e = obj_error(&format!("{SQUARE}f 1 \\\n 2 \\\n 9\n"));
    assert_eq!((e.line, e.kind), (5, ObjErrorKind::IndexOutOfRange { index: 9, count: 4 }));
}

#[test]
fn quirky_but_valid_forms_load() {
    let text = "# header comment\r\n\
                mtllib ./missing.mtl\r\n\
                o thing\r\n\
                g group1\r\n\
                s 1\r\n\
                v 0 0 0 1.0 0.5 0.25\r\n\
                v\t1.0e0  0 0 # trailing comment\r\n\
                v 1 1 0\r\n\
                v 0 \\\r\n 1 0\r\n\
                v 2E0 0.5e+0 -0.0\r\n\
                vt 0 0\r\nvt 1 0\r\nvn 0 0 1\r\nvp 0.5\r\n\
                usemtl red\r\n\
                \r\n\
                f 1/1 2/2 3/1 4/2\r\n\
                f 2//1 5//1 3//1 # a comment after a face, 7 8\r\n\
                l 1 2\r\np 3\r\n\
                f -4/1/1 -1/2/1 -3/1/1   \r\n\
                curv 0 1 1 2\r\n";
    let mesh = read_obj(text).unwrap();
    assert_eq!((mesh.vertex_count(), mesh.face_count()), (5, 3));
    assert_eq!(mesh.face(0), &[0, 1, 2, 3]);
    assert_eq!(mesh.face(2), &[1, 4, 2]);
    assert_eq!(mesh.positions()[3], nalgebra::Vector3::new(0.0, 1.0, 0.0));
    assert_eq!(mesh.positions()[4], nalgebra::Vector3::new(2.0, 0.5, 0.0));
}

#[test]
fn write_then_read_round_trips_exactly() {
    let mesh = polyddg::generate::hexagon_sphere(2);
    let back = read_obj(&write_obj(&mesh)).unwrap();
    assert_eq!(back.positions(), mesh.positions());
    assert_eq!(back.face_vertices(), mesh.face_vertices());
    assert_eq!(back.face_offsets(), mesh.face_offsets());
}

#[test]
fn every_shared_mesh_loads_with_the_documented_counts() {
    // (file, V, F, E, boundary loops, components) as listed in meshes/PROVENANCE.md.
    let expected = [
        ("blub_quadrangulated.obj", 7106, 7104, 14208, 0, 1),
        ("cube_mcguire_negative_indices.obj", 8, 6, 12, 0, 1),
        ("hexaSphere.obj", 1760, 882, 2640, 0, 1),
        ("mixedFaring.obj", 2310, 2258, 4570, 4, 1),
        ("mountain.obj", 25600, 50562, 76161, 1, 1),
        ("quadknot.obj", 1440, 1440, 2880, 0, 1),
        ("spot_control_mesh.obj", 188, 180, 366, 0, 1),
        ("spot_quadrangulated.obj", 2930, 2928, 5856, 0, 1),
        ("suzanne-half.obj", 912, 865, 1777, 2, 1),
        ("tetris.obj", 52, 16, 67, 1, 1),
        ("wingnut.obj", 3047, 6090, 9135, 0, 1),
    ];
    let dir = common::shared_mesh_dir();
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "obj") {
            seen += 1;
            let name = path.file_name().unwrap().to_str().unwrap();
            let mesh = read_obj(&std::fs::read_to_string(&path).unwrap()).unwrap_or_else(|e| panic!("{name}: {e}"));
            let d = mesh.diagnostics();
            let row = expected.iter().find(|r| r.0 == name).unwrap_or_else(|| panic!("{name} has no expected counts"));
            assert_eq!(
                (d.vertex_count, d.face_count, d.edge_count, d.boundary_loops, d.components),
                (row.1, row.2, row.3, row.4, row.5),
                "{name}"
            );
            assert!(d.is_manifold(), "{name}: {d}");
        }
    }
    assert_eq!(seen, expected.len());
}

#[test]
fn mangled_input_never_panics() {
    // Fuzz-style robustness: random byte edits, truncations and line shuffles
    // of a real file must give a mesh or an error, never a panic.
    let base = std::fs::read_to_string(common::shared_mesh_dir().join("cube_mcguire_negative_indices.obj")).unwrap();
    let alphabet: Vec<char> = "0123456789 -+./\\\n\r\tvfe#nanifxyz".chars().collect();
    let mut rng = common::Rng::new(2024);
    for _ in 0..3000 {
        let mut text: Vec<char> = base.chars().collect();
        for _ in 0..1 + rng.index(8) {
            let at = rng.index(text.len());
            match rng.index(3) {
                0 => text[at] = alphabet[rng.index(alphabet.len())],
                1 => {
                    text.remove(at);
                }
                _ => text.insert(at, alphabet[rng.index(alphabet.len())]),
            }
        }
        if rng.index(4) == 0 {
            text.truncate(rng.index(text.len() + 1));
        }
        let s: String = text.into_iter().collect();
        if let Ok(mesh) = read_obj(&s) {
            // Whatever loads is a valid mesh the operators accept.
            assert!(polyddg::dec::laplacian(&mesh, 1.0).is_ok());
            let _ = mesh.diagnostics();
        }
    }
}
