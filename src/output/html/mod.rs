//! `trajectory.html`: the run as one self-contained, animated page — a WebGL scene of the robot
//! moving through its obstacles and waypoints, playback controls, and small plots of joint
//! velocity, torque and clearance kept in step with it — that works from `file://` with no
//! network at all: every script, style, mesh and number is inside the file.
//!
//! # How it is built
//!
//! The page is `page.html` with four slots filled: the title, `viewer.css`, the scripts and the
//! data. The scripts are plain source files beside this one (`math.js`, `gl.js`, `camera.js`,
//! `scene.js`, `plots.js`, `viewer.js`, read in that order), joined into one strict-mode
//! function: no module loader, no build step, no generated code. The data is one JSON object
//! ([`payload`]) in a `<script type="application/json">` block, with every `<` written `\u003c`
//! so no text in it can close the block.
//!
//! **Hand-written WebGL 2, not three.js.** The page needs lit triangles in a few unit solids, a
//! tube, lines, flat-shaded meshes, back-to-front transparency and an orbit camera: the
//! renderer, its maths and the camera are 660 lines (math.js, gl.js, camera.js), the whole
//! viewer with its scene, plots and controls 1 600 lines and 68 kB of page. three.js 0.187 on
//! npm ships only ES modules (three.module.js, 659 kB, importing three.core.js, 1.47 MB; no
//! minified and no classic build), so inlining it would take a bundler and a minifier in the
//! build and a generated blob of some 700 kB in the repository — ten times the viewer, to be
//! regenerated and re-licensed with every release — and still leave the scene, plots and
//! controls to write. The hand-written renderer keeps the page small, carries no vendored code
//! or licence, and every line of it is ours to read, review and test.
//!
//! **The data comes from Rust.** Every per-sample number — capsule ends, link poses, the
//! end-effector pose, speeds, fractions of limits, clearances, window angles — is computed here
//! with the project's kinematics ([`frames`]); the page only interpolates linearly between the
//! samples of `trajectory.csv` and never evaluates the robot. End-effector positions and times
//! are embedded as f64, so the page's end-effector at any time is trajectory.csv interpolated,
//! to the last bit of a double; the rest as f32 (0.1 µm at 2 m), meshes quantised to 16 bits
//! ([`meshes`]). Nothing depends on the clock or the machine: the same run gives the same bytes.
//!
//! **Obstacles** are drawn from three unit solids by one function per shape ([`shapes`]).
//!
//! **Software WebGL.** Where the browser draws WebGL on the CPU (SwiftShader, llvmpipe: no GPU,
//! as in a virtual machine or a headless browser) the page turns multisampling off, which there
//! costs several times the frame time; everything else is the same.
//!
//! # What the page exposes
//!
//! When the first frame is drawn the root element gets `data-ready="true"` (`"error"` and a
//! message on the page if it cannot start), and `window.trajoptViewer` offers `seek(t)`,
//! `play()`, `pause()`, `drawn()` (time, end-effector position and capsule ends of the last
//! frame drawn) and `stats` (what the last frame drew, by kind, against what the data holds;
//! milliseconds from navigation to the first frame; script errors). Opening the file with
//! `#t=SECONDS` starts paused at that time. The browser test (`tests/browser/`) drives these.

mod encode;
mod frames;
mod meshes;
mod payload;
mod shapes;

use std::io;

use super::Report;

pub use meshes::{MAX_FILE_BYTES, MAX_TRIANGLES};
pub use payload::FORMAT;

/// The page around the slots `{{title}}`, `{{style}}`, `{{data}}` and `{{script}}`.
const PAGE: &str = include_str!("page.html");
const STYLE: &str = include_str!("viewer.css");
/// The viewer's sources, in the order they are joined.
const SCRIPTS: [(&str, &str); 6] = [
    ("math.js", include_str!("math.js")),
    ("gl.js", include_str!("gl.js")),
    ("camera.js", include_str!("camera.js")),
    ("scene.js", include_str!("scene.js")),
    ("plots.js", include_str!("plots.js")),
    ("viewer.js", include_str!("viewer.js")),
];

/// Renders `trajectory.html` into memory (the atomic writer puts it on disk).
pub fn trajectory_html(report: &Report) -> io::Result<Vec<u8>> {
    let meshes = meshes::embed(report.meshes, &report.problem.chain);
    let data = serde_json::to_string(&payload::payload(report, &meshes))
        .map_err(|e| io::Error::other(format!("cannot write the page's data: {e}")))?;
    let title = format!("{} — trajopt", report.problem.name);
    Ok(fill(
        PAGE,
        &[
            ("title", &escape_html(&title)),
            ("style", STYLE),
            ("data", &data.replace('<', "\\u003c")),
            ("script", &script()),
        ],
    )
    .into_bytes())
}

/// The viewer's sources as one strict-mode function, each under a comment naming its file.
fn script() -> String {
    let mut out = String::from("(function () {\n'use strict';\n");
    for (name, source) in SCRIPTS {
        out.push_str(&format!("// ---- {name} ----\n{source}\n"));
    }
    out.push_str("})();\n");
    out
}

/// `template` with every `{{key}}` replaced by its value, in one pass: text put in is never
/// scanned for slots again.
fn fill(template: &str, slots: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + slots.iter().map(|(_, v)| v.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        let Some(len) = rest[start..].find("}}") else {
            break;
        };
        let key = &rest[start + 2..start + len];
        out.push_str(&rest[..start]);
        match slots.iter().find(|(k, _)| *k == key) {
            Some((_, value)) => out.push_str(value),
            None => out.push_str(&rest[start..start + len + 2]),
        }
        rest = &rest[start + len + 2..];
    }
    out.push_str(rest);
    out
}

/// Text for HTML element content and attribute values.
fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests;
