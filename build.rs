//! Puts the git commit into `trajopt --version` (`TRAJOPT_COMMIT`): the short hash and commit
//! date of HEAD when building from a git checkout, `TRAJOPT_COMMIT` from the environment when a
//! packager sets it, and "unknown commit" otherwise (a source tarball, no git installed).

// Cargo reads a build script's instructions from its stdout.
#![allow(clippy::print_stdout)]

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    (out.status.success() && !text.trim().is_empty()).then(|| text.trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-env-changed=TRAJOPT_COMMIT");
    let commit = std::env::var("TRAJOPT_COMMIT").ok().or_else(|| {
        // Only this crate's own repository: not one a source tarball was unpacked inside.
        let manifest = std::env::var("CARGO_MANIFEST_DIR").ok()?;
        let top = git(&["rev-parse", "--show-toplevel"])?;
        if Path::new(&top).canonicalize().ok()? != Path::new(&manifest).canonicalize().ok()? {
            return None;
        }
        // Rebuild when HEAD moves: its file, the branch it points to, packed refs.
        if let (Some(dir), Some(common)) = (
            git(&["rev-parse", "--git-dir"]),
            git(&["rev-parse", "--git-common-dir"]),
        ) {
            println!("cargo:rerun-if-changed={dir}/HEAD");
            println!("cargo:rerun-if-changed={common}/packed-refs");
            if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
                let reference = Path::new(&common).join(branch);
                println!("cargo:rerun-if-changed={}", reference.display());
            }
        }
        git(&["log", "-1", "--format=%h %cs", "--abbrev=10"])
    });
    let commit = commit.unwrap_or_else(|| "unknown commit".to_string());
    println!("cargo:rustc-env=TRAJOPT_COMMIT={commit}");
}
