//! The folders of `src/` are the pipeline, and imports run one way: a module may use the modules
//! of lower layers only — never one of its own layer (the solver and the verifier are siblings
//! that know nothing of each other) nor one above. Checked on the source text: every
//! `crate::<module>` (and, in the binary, `trajopt::<module>`) outside comments, tests included.
//! Inside a folder, the files that name each other through `super::` form no circle either.
// Test code: its helpers may unwrap and print too (clippy.toml allows it in #[test] only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::print_stdout,
    clippy::print_stderr
)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Each top-level module of `src/` and its layer, bottom up.
const LAYERS: &[(&str, u32)] = &[
    ("diagnostic", 0),
    ("parallel", 0),
    ("testing", 0),
    // Reading the files a user names, with size caps.
    ("input", 1),
    ("model", 2),
    ("geometry", 3),
    ("kinematics", 4),
    ("dynamics", 5),
    ("problem", 6),
    // A joint-space planner: seeds for the solver, certificates for the task generator.
    ("planning", 7),
    ("scp", 8),
    ("verify", 8),
    ("output", 9),
    // Random benchmark tasks: problems written as files, certified by the planner and verifier.
    ("tasks", 10),
    ("cli", 11),
];

fn layer(module: &str) -> Option<u32> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, l)| *l)
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The modules a line of code names after `prefix` (`crate::` or `trajopt::`).
fn named_modules<'a>(code: &'a str, prefix: &str) -> Vec<&'a str> {
    code.match_indices(prefix)
        .filter(|(i, _)| {
            // A whole path segment: not `my_crate::` or `xcrate::`.
            !code[..*i]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '_')
        })
        .map(|(i, _)| {
            let rest = &code[i + prefix.len()..];
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            &rest[..end]
        })
        .filter(|m| !m.is_empty())
        .collect()
}

#[test]
fn imports_run_down_the_pipeline_only() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    files.sort();
    let mut violations = Vec::new();
    for file in &files {
        let rel = file.strip_prefix(&src).expect("under src/");
        let top = rel
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .map(|c| c.trim_end_matches(".rs"))
            .expect("a file name");
        if top == "lib" || top == "main" {
            continue;
        }
        let Some(own) = layer(top) else {
            violations.push(format!(
                "src/{}: module `{top}` has no layer: add it to LAYERS in tests/layers.rs",
                rel.display()
            ));
            continue;
        };
        let text = std::fs::read_to_string(file).expect("a readable source file");
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let named = named_modules(code, "crate::")
                .into_iter()
                .chain(named_modules(code, "trajopt::"));
            for module in named {
                match layer(module) {
                    Some(theirs) if module == top || theirs < own => {}
                    Some(theirs) => violations.push(format!(
                        "src/{}:{}: `{top}` (layer {own}) uses `{module}` (layer {theirs})",
                        rel.display(),
                        n + 1
                    )),
                    None => violations.push(format!(
                        "src/{}:{}: `{module}` has no layer: add it to LAYERS in tests/layers.rs",
                        rel.display(),
                        n + 1
                    )),
                }
            }
        }
    }
    assert!(
        violations.is_empty(),
        "imports against the pipeline:\n{}",
        violations.join("\n")
    );
}

/// The names a file's code uses through `super::`: `super::a::X`, `super::{a, b::Y}`.
fn super_names(code: &str) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for (i, _) in code.match_indices("super::") {
        let rest = &code[i + "super::".len()..];
        let group = match rest.strip_prefix('{') {
            Some(inner) => &inner[..inner.find('}').unwrap_or(inner.len())],
            None => rest,
        };
        for item in group.split(',') {
            let item = item.trim();
            let end = item
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(item.len());
            names.insert(item[..end].to_string());
            if rest.starts_with('{') {
                continue;
            }
            break;
        }
    }
    names
}

/// A circle in `uses` (file ⇒ sibling files it names), if there is one.
fn circle(uses: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        file: &str,
        uses: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(start) = path.iter().position(|p| p == file) {
            let mut found = path[start..].to_vec();
            found.push(file.to_string());
            return Some(found);
        }
        if !done.insert(file.to_string()) {
            return None;
        }
        path.push(file.to_string());
        for next in uses.get(file).into_iter().flatten() {
            if let Some(found) = visit(next, uses, path, done) {
                return Some(found);
            }
        }
        path.pop();
        None
    }
    let mut done = BTreeSet::new();
    uses.keys()
        .find_map(|file| visit(file, uses, &mut Vec::new(), &mut done))
}

#[test]
fn files_of_a_folder_use_each_other_without_circles() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut folders: BTreeMap<PathBuf, Vec<PathBuf>> = BTreeMap::new();
    for file in files {
        let dir = file.parent().expect("a folder").to_path_buf();
        folders.entry(dir).or_default().push(file);
    }
    let mut circles = Vec::new();
    for (dir, files) in &folders {
        let stem = |f: &Path| {
            f.file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("")
                .to_string()
        };
        let mut siblings: BTreeSet<String> = files.iter().map(|f| stem(f)).collect();
        siblings.remove("mod");
        for entry in std::fs::read_dir(dir).expect("a readable folder").flatten() {
            if entry.path().is_dir() {
                siblings.insert(entry.file_name().to_string_lossy().into_owned());
            }
        }
        let mut uses = BTreeMap::new();
        for file in files.iter().filter(|f| siblings.contains(&stem(f))) {
            let text = std::fs::read_to_string(file).expect("a readable source file");
            let code: String = text
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            let named: BTreeSet<String> = super_names(&code)
                .into_iter()
                .filter(|n| siblings.contains(n) && *n != stem(file))
                .collect();
            uses.insert(stem(file), named);
        }
        if let Some(found) = circle(&uses) {
            let rel = dir.strip_prefix(&src).unwrap_or(dir);
            circles.push(format!("src/{}: {}", rel.display(), found.join(" → ")));
        }
    }
    assert!(
        circles.is_empty(),
        "files that use each other:\n{}",
        circles.join("\n")
    );
}

#[test]
fn the_check_sees_paths_and_not_lookalikes() {
    assert_eq!(
        named_modules(
            "use crate::scp::{self, X}; crate::problem::load(p)",
            "crate::"
        ),
        ["scp", "problem"]
    );
    assert!(named_modules("use my_crate::scp;", "crate::").is_empty());
    assert_eq!(
        super_names("use super::orient::{self, Angles};\nuse super::{props::Props, reader};"),
        ["orient", "props", "reader"].map(String::from).into()
    );
}
