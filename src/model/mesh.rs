//! Mesh files: where a model's mesh file is, and the vertices in it.
//!
//! Paths are resolved once, by the loaders ([`resolve_path`]): MJCF files relative to the
//! compiler's `meshdir`, URDF files relative to the URDF (`file://` stripped). A ROS
//! `package://` path is kept as written, since only ROS can resolve it ([`is_ros_package`]).
//!
//! Vertices, for fitting collision capsules: STL (ASCII and binary) and Wavefront OBJ (`v`
//! lines). Only vertex positions are read; faces, normals and materials are ignored (a capsule
//! that encloses every vertex encloses their convex hull, hence the mesh).
//! [`read_triangles`] also reads the faces, for a mesh's volume and inertia.

use std::path::{Path, PathBuf};

/// The scheme of a ROS package path, which trajopt cannot resolve.
const ROS_PACKAGE: &str = "package://";

/// A mesh file path as a URDF writes it, resolved against `base` (the URDF's folder):
/// `file://` stripped, a relative path joined to `base`; a `package://` path as written.
pub fn resolve_path(base: &Path, written: &str) -> PathBuf {
    if written.starts_with(ROS_PACKAGE) {
        return PathBuf::from(written);
    }
    let file = Path::new(written.strip_prefix("file://").unwrap_or(written));
    if file.is_relative() {
        base.join(file)
    } else {
        file.to_path_buf()
    }
}

/// The mesh file at `path` as an absolute path (symbolic links resolved; `path` itself if that
/// fails), or `None` when no file is there.
pub fn existing_file(path: &Path) -> Option<PathBuf> {
    path.is_file()
        .then(|| path.canonicalize().unwrap_or_else(|_| path.to_path_buf()))
}

/// Whether a (resolved) mesh path is a ROS `package://` path, which no file is read from.
pub fn is_ros_package(path: &Path) -> bool {
    path.to_string_lossy().starts_with(ROS_PACKAGE)
}

use nalgebra::Vector3;

/// Reads the vertex positions of an `.stl` or `.obj` file (chosen by extension, case-insensitive;
/// an STL is binary when its size matches its triangle count, ASCII otherwise). `Err` says why
/// the file cannot be used.
pub fn read_vertices(path: &Path) -> Result<Vec<Vector3<f64>>, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = crate::input::read_bytes(path, super::MAX_MESH_BYTES).map_err(|e| e.to_string())?;
    let vertices = match ext.as_deref() {
        Some("stl") => stl(&bytes)?,
        Some("obj") => obj(&String::from_utf8_lossy(&bytes))?,
        _ => {
            return Err(
                "unsupported mesh format (trajopt reads .stl and .obj vertices only)".into(),
            );
        }
    };
    if vertices.is_empty() {
        return Err("the mesh has no vertices".into());
    }
    representable(&vertices)?;
    Ok(vertices)
}

/// Binary STL: 80-byte header, u32 triangle count, 50 bytes per triangle (normal, 3 vertices as
/// little-endian f32, u16 attribute). Anything else is read as ASCII.
fn stl(bytes: &[u8]) -> Result<Vec<Vector3<f64>>, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let f32_at = |o: usize| {
                f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
            };
            let mut vertices = Vec::with_capacity(3 * n);
            for t in 0..n {
                let base = 84 + 50 * t + 12; // skip the normal
                for k in 0..3 {
                    let o = base + 12 * k;
                    vertices.push(Vector3::new(f32_at(o), f32_at(o + 4), f32_at(o + 8)));
                }
            }
            return Ok(vertices);
        }
    }
    let text = String::from_utf8_lossy(bytes);
    if !text.trim_start().starts_with("solid") {
        return Err(
            "neither a binary STL (size does not match the triangle count) nor an ASCII STL (no 'solid')"
                .into(),
        );
    }
    let mut vertices = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("vertex") {
            vertices.push(three_numbers(words, i + 1)?);
        }
    }
    Ok(vertices)
}

/// OBJ: every `v x y z [w | r g b]` line.
fn obj(text: &str) -> Result<Vec<Vector3<f64>>, String> {
    let mut vertices = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            vertices.push(three_numbers(words, i + 1)?);
        }
    }
    Ok(vertices)
}

/// A triangle mesh as MuJoCo reads it for its volume: vertices rounded to `f32` (MuJoCo stores
/// them so), faces as vertex indices.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangles {
    pub vertices: Vec<Vector3<f64>>,
    pub faces: Vec<[usize; 3]>,
}

/// Reads the triangles of an `.stl` (binary or ASCII; MuJoCo itself reads binary only) or `.obj`
/// file. OBJ polygons are split into fans (MuJoCo splits quads the same way), and as in MuJoCo
/// only the faces of the file's first object or group are read.
pub fn read_triangles(path: &Path) -> Result<Triangles, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = crate::input::read_bytes(path, super::MAX_MESH_BYTES).map_err(|e| e.to_string())?;
    let mesh = match ext.as_deref() {
        Some("stl") => {
            let corners = stl(&bytes)?;
            let faces = (0..corners.len() / 3)
                .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                .collect();
            Triangles {
                vertices: corners,
                faces,
            }
        }
        Some("obj") => obj_triangles(&String::from_utf8_lossy(&bytes))?,
        _ => return Err("unsupported mesh format (trajopt reads .stl and .obj)".into()),
    };
    let mesh = Triangles {
        vertices: mesh
            .vertices
            .iter()
            .map(|v| v.map(|x| x as f32 as f64))
            .collect(),
        faces: mesh.faces,
    };
    representable(&mesh.vertices)?;
    if mesh.faces.is_empty() {
        return Err("the mesh has no faces".into());
    }
    Ok(mesh)
}

/// OBJ `v` lines and the `f` lines of the first object or group, fan-triangulated; indices are
/// 1-based, or negative counting back from the last vertex read.
fn obj_triangles(text: &str) -> Result<Triangles, String> {
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let mut first_shape_done = false;
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => vertices.push(three_numbers(words, i + 1)?),
            Some("o" | "g") if !faces.is_empty() => first_shape_done = true,
            Some("f") if !first_shape_done => {
                let mut corners = Vec::new();
                for word in words {
                    let index = word.split('/').next().unwrap_or_default();
                    let k: i64 = index
                        .parse()
                        .map_err(|_| format!("line {}: '{word}' is not a face index", i + 1))?;
                    let n = vertices.len() as i64;
                    let k = if k < 0 { n + k } else { k - 1 };
                    if !(0..n).contains(&k) {
                        return Err(format!("line {}: face index {index} has no vertex", i + 1));
                    }
                    corners.push(k as usize);
                }
                if corners.len() < 3 {
                    return Err(format!("line {}: a face needs three vertices", i + 1));
                }
                for k in 1..corners.len() - 1 {
                    faces.push([corners[0], corners[k], corners[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Ok(Triangles { vertices, faces })
}

fn three_numbers<'a>(
    mut words: impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<Vector3<f64>, String> {
    let mut v = Vector3::zeros();
    for k in 0..3 {
        let word = words
            .next()
            .ok_or_else(|| format!("line {line}: a vertex needs three coordinates"))?;
        v[k] = word
            .parse()
            .map_err(|_| format!("line {line}: '{word}' is not a number"))?;
    }
    Ok(v)
}

/// Every vertex finite and within the input bound of ±[`super::MAX_NUMBER`].
fn representable(vertices: &[Vector3<f64>]) -> Result<(), String> {
    match vertices.iter().find(|v| {
        !v.iter()
            .all(|x| x.is_finite() && x.abs() <= super::MAX_NUMBER)
    }) {
        Some(v) => Err(format!(
            "a vertex ({}, {}, {}) that is not finite or beyond ±{:e}",
            v.x,
            v.y,
            v.z,
            super::MAX_NUMBER
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_against_the_model_folder_except_absolute_and_package_paths() {
        let base = Path::new("robots/arm");
        let resolved = |w: &str| resolve_path(base, w);
        assert_eq!(
            resolved("meshes/a.stl"),
            Path::new("robots/arm/meshes/a.stl")
        );
        assert_eq!(
            resolved("file://meshes/a.stl"),
            Path::new("robots/arm/meshes/a.stl")
        );
        assert_eq!(resolved("file:///abs/a.stl"), Path::new("/abs/a.stl"));
        assert_eq!(resolved("/abs/a.stl"), Path::new("/abs/a.stl"));
        let package = resolved("package://arm/meshes/a.stl");
        assert_eq!(package, Path::new("package://arm/meshes/a.stl"));
        assert!(is_ros_package(&package));
        assert!(!is_ros_package(&resolved("meshes/a.stl")));
        assert_eq!(resolve_path(Path::new(""), "a.obj"), Path::new("a.obj"));
    }

    #[test]
    fn existing_files_are_made_absolute_and_others_are_none() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.stl");
        std::fs::write(&file, "solid a\n").unwrap();
        let found = existing_file(&file).unwrap();
        assert!(found.is_absolute() && found.ends_with("a.stl"), "{found:?}");
        assert_eq!(existing_file(&dir.path().join("b.stl")), None);
        assert_eq!(
            existing_file(dir.path()),
            None,
            "a folder is not a mesh file"
        );
        assert_eq!(existing_file(Path::new("package://arm/a.stl")), None);
    }

    fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut bytes = vec![0u8; 80];
        bytes.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
        for t in triangles {
            bytes.extend_from_slice(&[0u8; 12]);
            for v in t {
                for x in v {
                    bytes.extend_from_slice(&x.to_le_bytes());
                }
            }
            bytes.extend_from_slice(&[0u8; 2]);
        }
        bytes
    }

    #[test]
    fn reads_binary_and_ascii_stl_and_obj() {
        let dir = tempfile::tempdir().unwrap();
        let bin = dir.path().join("t.STL");
        // A header starting with "solid" must not fool the reader.
        let mut bytes = binary_stl(&[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.5]]]);
        bytes[..5].copy_from_slice(b"solid");
        std::fs::write(&bin, bytes).unwrap();
        let v = read_vertices(&bin).unwrap();
        assert_eq!(v.len(), 3);
        assert_eq!(v[2], Vector3::new(0.0, 2.0, 0.5));

        let ascii = dir.path().join("t.stl");
        std::fs::write(
            &ascii,
            "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 -2.5e-1\n  endloop\n endfacet\nendsolid t\n",
        )
        .unwrap();
        let v = read_vertices(&ascii).unwrap();
        assert_eq!(
            v,
            vec![
                Vector3::zeros(),
                Vector3::x(),
                Vector3::new(0.0, 1.0, -0.25)
            ]
        );

        let obj = dir.path().join("t.obj");
        std::fs::write(
            &obj,
            "# c\nv 1 2 3\nvn 0 0 1\nv 4 5 6 1.0\nvt 0 0\nf 1 2 2\n",
        )
        .unwrap();
        let v = read_vertices(&obj).unwrap();
        assert_eq!(
            v,
            vec![Vector3::new(1.0, 2.0, 3.0), Vector3::new(4.0, 5.0, 6.0)]
        );
    }

    #[test]
    fn reads_triangles_of_stl_and_obj() {
        let dir = tempfile::tempdir().unwrap();
        let bin = dir.path().join("t.stl");
        std::fs::write(
            &bin,
            binary_stl(&[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.1, 0.5]]]),
        )
        .unwrap();
        let t = read_triangles(&bin).unwrap();
        assert_eq!(t.faces, vec![[0, 1, 2]]);
        assert_eq!(t.vertices[2], Vector3::new(0.0, 0.1f32 as f64, 0.5));
        let obj = dir.path().join("t.obj");
        std::fs::write(
            &obj,
            "o first\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2//2 3/3/3 -1\no second\nv 0 0 1\nf 1 2 5\n",
        )
        .unwrap();
        let t = read_triangles(&obj).unwrap();
        // The quad is a fan of two triangles; the second object's face is not read.
        assert_eq!(t.faces, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(t.vertices.len(), 5);
        std::fs::write(&obj, "v 0 0 0\nf 1 2 3\n").unwrap();
        assert!(read_triangles(&obj).unwrap_err().contains("no vertex"));
        std::fs::write(&obj, "v 0 0 0\n").unwrap();
        assert!(read_triangles(&obj).unwrap_err().contains("no faces"));
    }

    #[test]
    fn bad_files_say_why() {
        let dir = tempfile::tempdir().unwrap();
        let missing = read_vertices(&dir.path().join("none.stl")).unwrap_err();
        assert!(missing.contains("cannot read"), "{missing}");
        let dae = dir.path().join("a.dae");
        std::fs::write(&dae, "<COLLADA/>").unwrap();
        assert!(read_vertices(&dae).unwrap_err().contains("unsupported"));
        let obj = dir.path().join("a.obj");
        std::fs::write(&obj, "v 1 x 3\n").unwrap();
        assert!(read_vertices(&obj).unwrap_err().contains("line 1"));
        std::fs::write(&obj, "f 1 2 3\n").unwrap();
        assert!(read_vertices(&obj).unwrap_err().contains("no vertices"));
        let stl = dir.path().join("a.stl");
        std::fs::write(&stl, "garbage").unwrap();
        assert!(read_vertices(&stl).unwrap_err().contains("STL"));
    }
}
