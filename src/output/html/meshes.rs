//! The link meshes the page draws: the triangles of every mesh file of [`Report::meshes`] (the
//! ones the MCAP recording links to), welded and quantised, ready to embed.
//!
//! Readers: binary and ASCII STL (facets), Wavefront OBJ (`v` and `f` lines; polygons as
//! triangle fans, negative indices counted back). Identical vertices are welded; positions are
//! quantised to 16 bits per axis over the mesh's bounding box (an error of at most 1/131070 of
//! the box, 2 µm on a 30 cm link) and rebuilt by the page from the box; indices are 16-bit when
//! the mesh has at most 65 536 vertices. Normals are not stored: the page shades the faces flat.
//!
//! A mesh that cannot be read (another format, a broken file, a file over [`MAX_FILE_BYTES`]) or
//! that would take the page past [`MAX_TRIANGLES`] is left out, with a note the page shows.
//!
//! [`Report::meshes`]: crate::output::Report::meshes

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Vector3};
use serde_json::{Value, json};

use super::encode;
use crate::kinematics::Chain;
use crate::kinematics::LinkMesh;

/// Largest mesh file read (bytes).
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// Most triangles embedded in one page, over all its meshes (about 10 MB of page).
pub const MAX_TRIANGLES: usize = 500_000;

/// A mesh ready for the page.
#[derive(Clone, Debug, PartialEq)]
pub struct EmbeddedMesh {
    /// Index into [`MeshSet::links`].
    pub link: usize,
    /// The file's name, for the page's notes.
    pub file: String,
    /// Pose of the mesh in the link frame, and its scale.
    pub pose: Isometry3<f64>,
    pub scale: Vector3<f64>,
    /// Bounding box: a vertex is `lo + q / 65535 · extent`, per axis.
    pub lo: [f32; 3],
    pub extent: [f32; 3],
    /// Quantised positions, three per vertex.
    pub positions: Vec<u16>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

impl EmbeddedMesh {
    pub fn vertices(&self) -> usize {
        self.positions.len() / 3
    }

    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn to_json(&self) -> Value {
        let p = self.pose.translation.vector;
        let q = self.pose.rotation;
        let indices = if self.vertices() <= 1 << 16 {
            let small: Vec<u16> = self.indices.iter().map(|&i| i as u16).collect();
            encode::u16s(&small)
        } else {
            encode::u32s(&self.indices)
        };
        json!({
            "link": self.link,
            "file": self.file,
            "position": [p.x, p.y, p.z],
            "rotation": [q.i, q.j, q.k, q.w],
            "scale": [self.scale.x, self.scale.y, self.scale.z],
            "lo": self.lo,
            "extent": self.extent,
            "positions": encode::u16s(&self.positions),
            "indices": indices,
            "triangles": self.triangles(),
        })
    }
}

/// The meshes of a run and the chain links they hang on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshSet {
    /// Chain link indices (into [`Chain::links`]) whose poses the page needs, in first-use order.
    pub links: Vec<usize>,
    pub meshes: Vec<EmbeddedMesh>,
    /// Why meshes were left out.
    pub notes: Vec<String>,
}

/// Reads and packs `meshes`, in order, within [`MAX_TRIANGLES`].
pub fn embed(meshes: &[LinkMesh], chain: &Chain) -> MeshSet {
    let mut set = MeshSet::default();
    let mut total = 0;
    for m in meshes {
        let file = m.file.file_name().map_or_else(
            || m.file.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        );
        let Some(link) = chain.links().iter().position(|l| l.name == m.link) else {
            set.notes
                .push(format!("{file}: link '{}' is not in the chain", m.link));
            continue;
        };
        let soup = match triangle_soup(&m.file) {
            Ok(soup) => soup,
            Err(e) => {
                set.notes.push(format!("{file} not drawn: {e}"));
                continue;
            }
        };
        let triangles = soup.len() / 3;
        if total + triangles > MAX_TRIANGLES {
            set.notes.push(format!(
                "{file} not drawn: its {triangles} triangles would take the page past \
                 {MAX_TRIANGLES}"
            ));
            continue;
        }
        total += triangles;
        let slot = match set.links.iter().position(|&l| l == link) {
            Some(slot) => slot,
            None => {
                set.links.push(link);
                set.links.len() - 1
            }
        };
        let (lo, extent, positions, indices) = weld_and_quantise(&soup);
        set.meshes.push(EmbeddedMesh {
            link: slot,
            file,
            pose: m.pose,
            scale: m.scale,
            lo,
            extent,
            positions,
            indices,
        });
    }
    set
}

/// The triangles of a mesh file, three vertices each.
pub fn triangle_soup(path: &Path) -> Result<Vec<[f32; 3]>, String> {
    let size = std::fs::metadata(path)
        .map_err(|e| format!("cannot read the file: {e}"))?
        .len();
    if size > MAX_FILE_BYTES {
        return Err(format!(
            "the file has {size} bytes, more than the {MAX_FILE_BYTES} read"
        ));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let soup = match ext.as_deref() {
        Some("stl") => stl(&bytes)?,
        Some("obj") => obj(&String::from_utf8_lossy(&bytes))?,
        _ => return Err("the page draws .stl and .obj meshes only".into()),
    };
    if soup.is_empty() {
        return Err("the mesh has no triangles".into());
    }
    if soup.iter().flatten().any(|x| !x.is_finite()) {
        return Err("the mesh has a non-finite vertex".into());
    }
    Ok(soup)
}

/// Binary STL (80-byte header, u32 count, 50 bytes a triangle) when the size matches the count,
/// ASCII STL (`vertex` lines, three a facet) otherwise.
fn stl(bytes: &[u8]) -> Result<Vec<[f32; 3]>, String> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let at =
                |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
            let mut soup = Vec::with_capacity(3 * n);
            for t in 0..n {
                let base = 84 + 50 * t + 12; // after the facet normal
                for k in 0..3 {
                    let o = base + 12 * k;
                    soup.push([at(o), at(o + 4), at(o + 8)]);
                }
            }
            return Ok(soup);
        }
    }
    let text = String::from_utf8_lossy(bytes);
    if !text.trim_start().starts_with("solid") {
        return Err(
            "neither a binary STL (size does not match the triangle count) nor an ASCII STL".into(),
        );
    }
    let mut soup = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("vertex") {
            soup.push(three(words, i + 1)?);
        }
    }
    if !soup.len().is_multiple_of(3) {
        return Err("an ASCII STL facet without three vertices".into());
    }
    Ok(soup)
}

/// OBJ faces as triangle fans over the `v` positions.
fn obj(text: &str) -> Result<Vec<[f32; 3]>, String> {
    let mut vertices: Vec<[f32; 3]> = Vec::new();
    let mut soup = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => vertices.push(three(words, i + 1)?),
            Some("f") => {
                let corners = words
                    .map(|w| {
                        obj_index(w, vertices.len())
                            .ok_or_else(|| format!("line {}: bad face corner '{w}'", i + 1))
                    })
                    .collect::<Result<Vec<usize>, String>>()?;
                for k in 1..corners.len().saturating_sub(1) {
                    for c in [corners[0], corners[k], corners[k + 1]] {
                        soup.push(vertices[c]);
                    }
                }
            }
            _ => {}
        }
    }
    Ok(soup)
}

/// The 0-based vertex of an OBJ face corner `v`, `v/t`, `v//n` or `v/t/n` (1-based, or negative
/// counting back from the last vertex read), if it names one of the `n` read so far.
fn obj_index(corner: &str, n: usize) -> Option<usize> {
    let v: i64 = corner.split('/').next()?.parse().ok()?;
    let index = if v < 0 { n as i64 + v } else { v - 1 };
    (0..n as i64).contains(&index).then_some(index as usize)
}

fn three<'a>(mut words: impl Iterator<Item = &'a str>, line: usize) -> Result<[f32; 3], String> {
    let mut v = [0.0f32; 3];
    for x in &mut v {
        *x = words
            .next()
            .and_then(|w| w.parse().ok())
            .ok_or_else(|| format!("line {line}: expected three numbers"))?;
    }
    Ok(v)
}

/// Welds equal vertices (first-seen order) and quantises them over their bounding box.
fn weld_and_quantise(soup: &[[f32; 3]]) -> ([f32; 3], [f32; 3], Vec<u16>, Vec<u32>) {
    let mut index: HashMap<[u32; 3], u32> = HashMap::new();
    let mut unique: Vec<[f32; 3]> = Vec::new();
    let indices: Vec<u32> = soup
        .iter()
        .map(|v| {
            // +0.0 for −0.0, so that the two weld.
            let v = v.map(|x| x + 0.0);
            *index.entry(v.map(f32::to_bits)).or_insert_with(|| {
                unique.push(v);
                (unique.len() - 1) as u32
            })
        })
        .collect();
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for v in &unique {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    let extent: [f32; 3] = std::array::from_fn(|k| hi[k] - lo[k]);
    let positions = unique
        .iter()
        .flat_map(|v| {
            (0..3).map(move |k| {
                if extent[k] > 0.0 {
                    let f = (f64::from(v[k]) - f64::from(lo[k])) / f64::from(extent[k]);
                    (f * 65535.0).round().clamp(0.0, 65535.0) as u16
                } else {
                    0
                }
            })
        })
        .collect();
    (lo, extent, positions, indices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh::read_vertices;
    use std::path::PathBuf;

    fn meshes_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/meshes")
    }

    fn dequantised(m: &EmbeddedMesh, v: usize) -> Vector3<f64> {
        Vector3::from_fn(|k, _| {
            f64::from(m.lo[k])
                + f64::from(m.positions[3 * v + k]) / 65535.0 * f64::from(m.extent[k])
        })
    }

    #[test]
    fn the_test_model_meshes_embed_every_vertex_and_triangle() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/capsules");
        let model = crate::model::load(&dir.join("mesh_arm.xml")).expect("test model");
        let chain = Chain::from_model(&model, Some("tcp")).expect("chain");
        let links = crate::kinematics::link_meshes(&model, &chain);
        let set = embed(&links, &chain);
        assert!(set.notes.is_empty(), "{:?}", set.notes);
        let files: Vec<&str> = set.meshes.iter().map(|m| m.file.as_str()).collect();
        assert_eq!(files, ["cube.stl", "link.obj", "wedge_binary.stl"]);
        let names: Vec<&str> = set
            .links
            .iter()
            .map(|&l| chain.links()[l].name.as_str())
            .collect();
        assert_eq!(names, ["base", "link2", "link3"]);
        for (m, file) in set.meshes.iter().zip(files) {
            // Every vertex the model's own reader finds is a welded vertex, within quantisation.
            let reference = read_vertices(&meshes_dir().join(file)).expect("reference vertices");
            let tolerance = m.extent.iter().fold(0.0f64, |a, &e| a.max(f64::from(e))) / 65535.0;
            for r in &reference {
                let nearest = (0..m.vertices())
                    .map(|v| (dequantised(m, v) - r).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(nearest <= tolerance, "{file}: {r:?} off by {nearest}");
            }
            assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices()));
        }
        // A cube: 8 corners, 12 triangles.
        assert_eq!(
            (set.meshes[0].vertices(), set.meshes[0].triangles()),
            (8, 12)
        );
    }

    #[test]
    fn obj_polygons_become_fans_and_negative_indices_count_back() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1/1 2//1 3 4\nf -4 -3 -1\n";
        let soup = obj(text).unwrap();
        assert_eq!(soup.len(), 9);
        assert_eq!(
            soup[3..6],
            [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
        );
        assert_eq!(
            soup[6..9],
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        assert!(obj("v 0 0 0\nf 1 2 3\n").is_err());
        assert!(obj("v 0 0\n").is_err());
    }

    #[test]
    fn unreadable_and_unsupported_meshes_are_left_out_with_a_note() {
        let tmp = tempfile::tempdir().unwrap();
        let dae = tmp.path().join("part.dae");
        std::fs::write(&dae, "<COLLADA/>").unwrap();
        let bad = tmp.path().join("bad.stl");
        std::fs::write(&bad, "not an stl").unwrap();
        let chain = crate::verify::test_problem::chain();
        let mesh = |file: &Path, link: &str| LinkMesh {
            link: link.into(),
            pose: Isometry3::identity(),
            file: file.to_path_buf(),
            scale: Vector3::repeat(1.0),
        };
        let cube = meshes_dir().join("cube.stl");
        let set = embed(
            &[
                mesh(&dae, "upper"),
                mesh(&bad, "upper"),
                mesh(&cube, "nowhere"),
                mesh(&cube, "fore"),
            ],
            &chain,
        );
        assert_eq!(set.meshes.len(), 1);
        assert_eq!(set.links, [1], "upper, fore, tip: fore is chain link 1");
        assert_eq!(set.notes.len(), 3, "{:?}", set.notes);
        assert!(set.notes[0].contains("part.dae") && set.notes[0].contains(".stl and .obj"));
        assert!(set.notes[1].contains("bad.stl"));
        assert!(set.notes[2].contains("nowhere"));
    }

    #[test]
    fn quantisation_spans_the_box_and_welds_signed_zeros() {
        let soup = [[0.0, -0.0, 1.0], [2.0, 0.0, 1.0], [-0.0, 0.0, 1.0]];
        let (lo, extent, positions, indices) = weld_and_quantise(&soup);
        assert_eq!(indices, [0, 1, 0]);
        assert_eq!((lo, extent), ([0.0, 0.0, 1.0], [2.0, 0.0, 0.0]));
        assert_eq!(positions, [0, 0, 0, 65535, 0, 0]);
    }
}
