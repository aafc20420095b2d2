//! The only file writer: every output file is written under a temporary name in its target
//! directory, flushed to disk, then renamed into place, so a reader never sees a half-written
//! file and a failure while writing leaves no partial output file behind.
//!
//! Names are plain file names (`summary.json`) or one of [`SUBDIRS`] followed by `/` and a plain
//! file name (`plots/joints.svg`); the subdirectory is created with the files and its temporaries
//! live in it, so every rename stays inside one directory.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::parallel;

/// Distinguishes the temporary files of concurrent writers in one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// An I/O error that names the path it happened on.
fn at(path: &Path, what: &str, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("{what} {}: {e}", path.display()))
}

/// The temporary name of `name` in `dir`: hidden, unique to this process and call.
fn temp_path(dir: &Path, name: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// Subdirectories of the output directory that output names may use, one level deep.
pub const SUBDIRS: &[&str] = &["plots"];

/// A plain file name: no directory part, not `.`/`..`, not empty.
fn is_plain(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\'])
        && Path::new(name).file_name().is_some_and(|f| f == name)
}

/// Splits an output name into its subdirectory (one of [`SUBDIRS`], if any) and its plain file
/// name; anything else is an error naming it.
fn split_name<'n>(dir: &Path, name: &'n str) -> io::Result<(Option<&'n str>, &'n str)> {
    let split = match name.split_once('/') {
        Some((sub, file)) if SUBDIRS.contains(&sub) && is_plain(file) => Some((Some(sub), file)),
        Some(_) => None,
        None if is_plain(name) => Some((None, name)),
        None => None,
    };
    split.ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "output file name '{name}' (in {}) must be a plain file name, optionally in one of \
                 the subdirectories {SUBDIRS:?}",
                dir.display()
            ),
        )
    })
}

fn write_temp(path: &Path, contents: &[u8]) -> io::Result<()> {
    let mut file = File::create(path).map_err(|e| at(path, "cannot create", e))?;
    file.write_all(contents)
        .map_err(|e| at(path, "cannot write", e))?;
    file.sync_all().map_err(|e| at(path, "cannot flush", e))
}

/// Writes `files` (name, contents) into `dir`, creating it if needed: first every file under a
/// temporary name, then renames them all into place. If any temporary write fails, the
/// temporaries already written are removed and no output file is touched; a rename can only fail
/// after the others succeeded on a broken file system (names and directories in the way are
/// refused up front), and then every file in place is complete. Errors name the path.
pub fn write_outputs<C: AsRef<[u8]> + Sync>(dir: &Path, files: &[(&str, C)]) -> io::Result<()> {
    let names: Vec<&str> = files.iter().map(|(name, _)| *name).collect();
    write_rendered(dir, &names, |i| Ok(&files[i].1))
}

/// [`write_outputs`] of the files `names`, the contents of file i made by `render(i)`: each file
/// is rendered, written and flushed as soon as a processor is free, so that one file's flush
/// waits on the disk while others render. A failed render counts as a failed write.
pub fn write_rendered<C: AsRef<[u8]>>(
    dir: &Path,
    names: &[&str],
    render: impl Fn(usize) -> io::Result<C> + Sync,
) -> io::Result<()> {
    write_outputs_with(dir, names, names.len(), render, write_temp)
}

/// [`write_rendered`] on up to `threads` threads with the temporary-file writer as a parameter
/// (tests inject failures).
fn write_outputs_with<C: AsRef<[u8]>>(
    dir: &Path,
    names: &[&str],
    threads: usize,
    render: impl Fn(usize) -> io::Result<C> + Sync,
    write: impl Fn(&Path, &[u8]) -> io::Result<()> + Sync,
) -> io::Result<()> {
    let mut split = Vec::with_capacity(names.len());
    for name in names {
        split.push(split_name(dir, name)?);
    }
    fs::create_dir_all(dir).map_err(|e| at(dir, "cannot create directory", e))?;
    // Anything in the way would make a later step fail after others succeeded: refuse first.
    let mut subdirs: Vec<&str> = split.iter().filter_map(|(sub, _)| *sub).collect();
    subdirs.sort_unstable();
    subdirs.dedup();
    for sub in &subdirs {
        let path = dir.join(sub);
        if path.exists() && !path.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!("cannot write into {}: a file is in the way", path.display()),
            ));
        }
    }
    for name in names {
        let target = dir.join(name);
        if target.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!(
                    "cannot write {}: a directory is in the way",
                    target.display()
                ),
            ));
        }
    }
    // Subdirectories this call creates, removed again if a temporary write fails.
    let mut created: Vec<PathBuf> = Vec::new();
    for sub in &subdirs {
        let path = dir.join(sub);
        if !path.is_dir() {
            if let Err(e) = fs::create_dir(&path) {
                remove_dirs(&created);
                return Err(at(&path, "cannot create directory", e));
            }
            created.push(path);
        }
    }
    // Per file its (temporary, target) once a write was tried, and the outcome; after a failure
    // the files not yet started are left alone.
    let failed = AtomicBool::new(false);
    let indices: Vec<usize> = (0..names.len()).collect();
    let written = parallel::map(&indices, threads, |&i| {
        if failed.load(Ordering::Relaxed) {
            return (None, Ok(()));
        }
        let (sub, file) = split[i];
        let parent = sub.map_or_else(|| dir.to_path_buf(), |s| dir.join(s));
        let outcome = match render(i) {
            Ok(contents) => {
                let temp = temp_path(&parent, file);
                let result = write(&temp, contents.as_ref());
                (Some((temp, parent.join(file))), result)
            }
            Err(e) => (None, Err(e)),
        };
        if outcome.1.is_err() {
            failed.store(true, Ordering::Relaxed);
        }
        outcome
    });
    // Recorded even when the write failed, so a partly written temporary is cleaned up too.
    let temps: Vec<(PathBuf, PathBuf)> = written.iter().filter_map(|(t, _)| t.clone()).collect();
    if let Some(e) = written.into_iter().find_map(|(_, result)| result.err()) {
        remove_all(&temps);
        remove_dirs(&created);
        return Err(e);
    }
    for (i, (temp, target)) in temps.iter().enumerate() {
        if let Err(e) = fs::rename(temp, target) {
            remove_all(&temps[i..]);
            return Err(at(target, "cannot move into place", e));
        }
    }
    Ok(())
}

/// Removes directories this call created (best effort; only empty ones go).
fn remove_dirs(dirs: &[PathBuf]) {
    for d in dirs {
        let _ = fs::remove_dir(d);
    }
}

fn remove_all(temps: &[(PathBuf, PathBuf)]) {
    for (temp, _) in temps {
        // Best effort: the original error is the one to report.
        let _ = fs::remove_file(temp);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::testing::listing;

    /// [`write_outputs`] on one thread, so that an injected writer sees the files in order.
    fn write_in_order(
        dir: &Path,
        files: &[(&str, &str)],
        write: impl Fn(&Path, &[u8]) -> io::Result<()> + Sync,
    ) -> io::Result<()> {
        let names: Vec<&str> = files.iter().map(|(name, _)| *name).collect();
        write_outputs_with(dir, &names, 1, |i| Ok(files[i].1), write)
    }

    #[test]
    fn writes_every_file_and_leaves_no_temporaries() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out/nested");
        write_outputs(
            &dir,
            &[
                ("a.csv", "x\n1\n".to_string()),
                ("b.json", "{}".to_string()),
            ],
        )
        .unwrap();
        assert_eq!(listing(&dir), ["a.csv", "b.json"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "x\n1\n");
        // Overwrites in place; bytes work too.
        write_outputs(&dir, &[("a.csv", b"y\n".to_vec())]).unwrap();
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "y\n");
        assert_eq!(listing(&dir), ["a.csv", "b.json"]);
    }

    #[test]
    fn a_failed_write_leaves_neither_temporaries_nor_outputs() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        // A directory with the second output's name: the rename would fail, so nothing at all
        // is written, not even the first file.
        fs::create_dir(dir.join("b.csv")).unwrap();
        let err = write_outputs(dir, &[("a.csv", "1"), ("b.csv", "2")]).unwrap_err();
        assert!(err.to_string().contains("b.csv"), "{err}");
        assert_eq!(listing(dir), ["b.csv"]);
    }

    #[test]
    fn a_failing_temporary_write_cleans_up_and_touches_no_output() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        fs::write(dir.join("a.csv"), "old").unwrap();
        let calls = AtomicU64::new(0);
        let flaky = |path: &Path, contents: &[u8]| {
            if calls.fetch_add(1, Ordering::Relaxed) == 2 {
                // Half-written, then the disk fills up.
                fs::write(path, &contents[..1])?;
                return Err(at(path, "cannot write", io::Error::other("disk full")));
            }
            write_temp(path, contents)
        };
        let files = [("a.csv", "new a"), ("b.csv", "new b"), ("c.json", "{}")];
        let err = write_in_order(dir, &files, flaky).unwrap_err();
        assert!(err.to_string().contains(".c.json.tmp-"), "{err}");
        assert_eq!(listing(dir), ["a.csv"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
    }

    #[test]
    fn a_failing_render_writes_nothing_and_leaves_the_outputs_as_they_were() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        fs::write(dir.join("a.csv"), "old").unwrap();
        let names = ["a.csv", "plots/p.svg", "b.csv", "plots/q.svg"];
        let err = write_rendered(dir, &names, |i| match i {
            2 => Err(io::Error::other("cannot draw a plot")),
            _ => Ok(format!("new {i}")),
        })
        .unwrap_err();
        assert!(err.to_string().contains("cannot draw"), "{err}");
        assert_eq!(listing(dir), ["a.csv"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
        // Rendered at once, written in place together.
        write_rendered(dir, &names, |i| Ok(format!("new {i}"))).unwrap();
        assert_eq!(listing(dir), ["a.csv", "b.csv", "plots"]);
        assert_eq!(
            fs::read_to_string(dir.join("plots/q.svg")).unwrap(),
            "new 3"
        );
    }

    #[test]
    fn one_plots_subdirectory_is_written_with_the_rest() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        write_outputs(&dir, &[("a.csv", "1"), ("plots/p.svg", "<svg/>")]).unwrap();
        assert_eq!(listing(&dir), ["a.csv", "plots"]);
        assert_eq!(listing(&dir.join("plots")), ["p.svg"]);
        assert_eq!(
            fs::read_to_string(dir.join("plots/p.svg")).unwrap(),
            "<svg/>"
        );
        // Again, into the existing subdirectory.
        write_outputs(
            &dir,
            &[("plots/p.svg", "<svg></svg>"), ("plots/q.svg", "q")],
        )
        .unwrap();
        assert_eq!(listing(&dir.join("plots")), ["p.svg", "q.svg"]);
        assert_eq!(
            fs::read_to_string(dir.join("plots/p.svg")).unwrap(),
            "<svg></svg>"
        );
    }

    #[test]
    fn other_subdirectories_and_deeper_names_are_refused() {
        let tmp = tempfile::tempdir().unwrap();
        for bad in [
            "other/a.svg",
            "plots/",
            "plots/..",
            "plots/sub/a.svg",
            "plots\\a.svg",
            "/plots/a.svg",
            "./plots/a.svg",
            "plots//a.svg",
        ] {
            let err = write_outputs(tmp.path(), &[("a.csv", "1"), (bad, "x")]).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput, "{bad}");
            assert!(err.to_string().contains(bad), "{err}");
        }
        assert!(listing(tmp.path()).is_empty());
    }

    #[test]
    fn a_file_in_place_of_the_subdirectory_is_refused_before_writing() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        fs::write(dir.join("plots"), "not a directory").unwrap();
        let err = write_outputs(dir, &[("a.csv", "1"), ("plots/p.svg", "x")]).unwrap_err();
        assert!(err.to_string().contains("plots"), "{err}");
        assert_eq!(listing(dir), ["plots"]);
    }

    #[test]
    fn a_failing_write_in_the_subdirectory_leaves_nothing_behind() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        let calls = AtomicU64::new(0);
        let flaky = |path: &Path, contents: &[u8]| {
            if calls.fetch_add(1, Ordering::Relaxed) == 2 {
                fs::write(path, &contents[..1])?;
                return Err(at(path, "cannot write", io::Error::other("disk full")));
            }
            write_temp(path, contents)
        };
        let files = [("a.csv", "a"), ("plots/p.svg", "p"), ("plots/q.svg", "q")];
        let err = write_in_order(dir, &files, flaky).unwrap_err();
        assert!(err.to_string().contains(".q.svg.tmp-"), "{err}");
        // Neither outputs nor temporaries, and the subdirectory this call made is gone again.
        assert!(listing(dir).is_empty(), "{:?}", listing(dir));

        // An existing subdirectory and its files are left as they were.
        fs::create_dir(dir.join("plots")).unwrap();
        fs::write(dir.join("plots/p.svg"), "old").unwrap();
        calls.store(0, Ordering::Relaxed);
        write_in_order(dir, &files, flaky).unwrap_err();
        assert_eq!(listing(dir), ["plots"]);
        assert_eq!(listing(&dir.join("plots")), ["p.svg"]);
        assert_eq!(fs::read_to_string(dir.join("plots/p.svg")).unwrap(), "old");
    }

    #[test]
    fn bad_names_and_unwritable_directories_are_errors_naming_the_path() {
        let tmp = tempfile::tempdir().unwrap();
        let err = write_outputs(tmp.path(), &[("../x.csv", "1")]).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        assert!(err.to_string().contains("../x.csv"));
        assert!(listing(tmp.path()).is_empty());

        let file = tmp.path().join("plain_file");
        fs::write(&file, "x").unwrap();
        let err = write_outputs(&file.join("sub"), &[("a.csv", "1")]).unwrap_err();
        assert!(err.to_string().contains("plain_file"), "{err}");
    }
}
