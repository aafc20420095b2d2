//! The only file writer, and the results folder as a whole: a run's files are written into a
//! sibling temporary folder (`.NAME.tmp-PID-N` beside `NAME`), each flushed to disk, and the
//! folder is then swapped in with one rename, so that `NAME` always holds exactly one complete
//! run — the earlier one or this one, never a mix, and no file of an earlier run that this run
//! does not write (`--no-mcap` after a run with MCAP).
//!
//! The swap: a new folder is renamed into place; over an existing one, Linux's
//! `renameat2(RENAME_EXCHANGE)` exchanges the two atomically and the old run, now under the
//! temporary name, is removed. Where the exchange is unavailable (another OS, a file system
//! without it) the old folder is renamed aside to `.NAME.old-PID-N` and the new one into place:
//! between the two renames `NAME` is briefly absent, and the next run puts an orphaned `.old`
//! folder back if `NAME` is still missing. An existing folder is replaced only when everything
//! in it is a trajopt output (or it is empty): `-o ~/Documents` is refused, not emptied.
//!
//! Temporaries of this process are listed in [`PENDING`], which [`remove_pending`] clears (the
//! command line calls it when SIGINT or SIGTERM arrives); those of a process that was killed
//! outright are found by the next run into the same folder, by their name and their dead PID,
//! and removed. On failure nothing is created: neither the folder nor its missing parents.
//!
//! Names are plain file names (`summary.json`) or one of [`SUBDIRS`] followed by `/` and a plain
//! file name (`plots/joints.svg`).

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::parallel;

/// Distinguishes the temporary folders of concurrent writers in one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary folders this process is writing, removed by [`remove_pending`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// An I/O error that names the path it happened on.
fn at(path: &Path, what: &str, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("{what} {}: {e}", path.display()))
}

/// A sibling of `dir` named `.NAME.{kind}-PID-N`: hidden, unique to this process and call.
fn sibling(parent: &Path, name: &str, kind: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent.join(format!(".{name}.{kind}-{}-{n}", std::process::id()))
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

/// Writes `files` (name, contents) as the whole content of the folder `dir` (see the module
/// doc). Errors name the path.
pub fn write_outputs<C: AsRef<[u8]> + Sync>(dir: &Path, files: &[(&str, C)]) -> io::Result<()> {
    let names: Vec<&str> = files.iter().map(|(name, _)| *name).collect();
    write_rendered(dir, &names, &names, |i| Ok(&files[i].1))
}

/// [`write_outputs`] of the files `names`, the contents of file i made by `render(i)`: each file
/// is rendered, written and flushed as soon as a processor is free. A failed render counts as a
/// failed write. An existing `dir` is replaced only if every entry in it is one of `known`
/// (output names, as `names`; `plots/x.svg` stands for the `plots` folder) or it is empty.
pub fn write_rendered<C: AsRef<[u8]>>(
    dir: &Path,
    names: &[&str],
    known: &[&str],
    render: impl Fn(usize) -> io::Result<C> + Sync,
) -> io::Result<()> {
    write_outputs_with(dir, names, known, names.len(), render, write_temp)
}

/// Removes the temporary folders of this process (best effort), e.g. when a signal ends it.
pub fn remove_pending() {
    let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
    for temp in pending.iter() {
        let _ = fs::remove_dir_all(temp);
    }
}

/// `dir` split into its parent folder and its name; `.`, `..` and `/` are resolved first.
fn parent_and_name(dir: &Path) -> io::Result<(PathBuf, String)> {
    let resolved;
    let dir = match dir.file_name() {
        Some(_) => dir,
        None => {
            resolved = std::path::absolute(dir)
                .and_then(|d| fs::canonicalize(&d).or(Ok(d)))
                .map_err(|e| at(dir, "cannot resolve", e))?;
            &resolved
        }
    };
    let (Some(name), parent) = (dir.file_name(), dir.parent()) else {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "cannot write the results to {}: it has no name\n  hint: name a folder with \
                 -o, e.g. -o out/run",
                dir.display()
            ),
        ));
    };
    let parent = match parent {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name.to_string_lossy().into_owned()))
}

/// Refuses to replace `dir` unless every entry in it is a known output (or a stale temporary).
fn check_replaceable(dir: &Path, known: &[&str]) -> io::Result<()> {
    let meta = match fs::symlink_metadata(dir) {
        Ok(meta) => meta,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(at(dir, "cannot inspect", e)),
    };
    if !meta.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            format!(
                "cannot write the results to {}: it is not a folder\n  hint: name a new or \
                 empty folder with -o",
                dir.display()
            ),
        ));
    }
    let tops: Vec<&str> = known
        .iter()
        .map(|n| n.split_once('/').map_or(*n, |(sub, _)| sub))
        .collect();
    for entry in fs::read_dir(dir).map_err(|e| at(dir, "cannot list", e))? {
        let entry = entry.map_err(|e| at(dir, "cannot list", e))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let temporary = name.starts_with('.') && name.contains(".tmp-");
        if !tops.contains(&name.as_ref()) && !temporary {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!(
                    "cannot replace {}: it holds '{name}', which trajopt does not write\n  hint: a \
                     results folder is replaced as a whole, so name a new or empty folder with -o \
                     (or move '{name}' away)",
                    dir.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Whether process `pid` is alive (on other systems than Unix: assumed alive).
fn alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return false;
        };
        // SAFETY: kill with signal 0 only checks that the process exists.
        let r = unsafe { libc::kill(pid, 0) };
        r == 0 || io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Removes the temporaries of dead writers of `parent/name` and, if `name` is missing, puts
/// back an earlier run left aside by a writer killed between its two renames.
fn clean_stale(parent: &Path, name: &str) {
    let Ok(entries) = fs::read_dir(parent) else {
        return;
    };
    let prefix = format!(".{name}.");
    for entry in entries.flatten() {
        let file = entry.file_name();
        let file = file.to_string_lossy();
        let Some(rest) = file.strip_prefix(&prefix) else {
            continue;
        };
        let Some((kind, tail)) = rest.split_once('-') else {
            continue;
        };
        let pid = tail.split('-').next().and_then(|p| p.parse::<u32>().ok());
        let Some(pid) = pid.filter(|&p| !alive(p)) else {
            continue;
        };
        let path = entry.path();
        let _ = pid;
        match kind {
            "tmp" => {
                let _ = fs::remove_dir_all(&path);
            }
            "old" if !parent.join(name).exists() => {
                let _ = fs::rename(&path, parent.join(name));
            }
            "old" => {
                let _ = fs::remove_dir_all(&path);
            }
            _ => {}
        }
    }
}

/// Exchanges the folders `a` and `b` atomically: `Ok(false)` where that is not supported.
fn exchange(a: &Path, b: &Path) -> io::Result<bool> {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        use std::os::unix::ffi::OsStrExt;
        let c = |p: &Path| {
            std::ffi::CString::new(p.as_os_str().as_bytes())
                .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, e))
        };
        let (ca, cb) = (c(a)?, c(b)?);
        // SAFETY: renameat2 reads two NUL-terminated paths relative to the working directory.
        let r = unsafe {
            libc::renameat2(
                libc::AT_FDCWD,
                ca.as_ptr(),
                libc::AT_FDCWD,
                cb.as_ptr(),
                libc::RENAME_EXCHANGE,
            )
        };
        if r == 0 {
            return Ok(true);
        }
        let e = io::Error::last_os_error();
        match e.raw_os_error() {
            Some(libc::EINVAL | libc::ENOSYS | libc::EOPNOTSUPP) => Ok(false),
            _ => Err(e),
        }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        let _ = (a, b);
        Ok(false)
    }
}

/// Puts the complete folder `temp` in place of `dir` (see the module doc).
fn swap_in(temp: &Path, dir: &Path, parent: &Path, name: &str) -> io::Result<()> {
    if !dir.exists() {
        return fs::rename(temp, dir).map_err(|e| at(dir, "cannot move the results into", e));
    }
    if exchange(temp, dir).map_err(|e| at(dir, "cannot swap the results into", e))? {
        // `temp` now holds the earlier run.
        return fs::remove_dir_all(temp)
            .map_err(|e| at(temp, "cannot remove the earlier run in", e));
    }
    let aside = sibling(parent, name, "old");
    fs::rename(dir, &aside).map_err(|e| at(dir, "cannot move the earlier run out of", e))?;
    if let Err(e) = fs::rename(temp, dir) {
        let _ = fs::rename(&aside, dir);
        return Err(at(dir, "cannot move the results into", e));
    }
    fs::remove_dir_all(&aside).map_err(|e| at(&aside, "cannot remove the earlier run in", e))
}

/// The first ancestor of `path` (itself included) that does not exist, if any.
fn first_missing(path: &Path) -> Option<PathBuf> {
    let mut missing = None;
    for ancestor in path.ancestors() {
        if ancestor.as_os_str().is_empty() || ancestor.exists() {
            break;
        }
        missing = Some(ancestor.to_path_buf());
    }
    missing
}

/// [`write_rendered`] on up to `threads` threads with the temporary-file writer as a parameter
/// (tests inject failures).
fn write_outputs_with<C: AsRef<[u8]>>(
    dir: &Path,
    names: &[&str],
    known: &[&str],
    threads: usize,
    render: impl Fn(usize) -> io::Result<C> + Sync,
    write: impl Fn(&Path, &[u8]) -> io::Result<()> + Sync,
) -> io::Result<()> {
    let mut split = Vec::with_capacity(names.len());
    for name in names {
        split.push(split_name(dir, name)?);
    }
    let (parent, name) = parent_and_name(dir)?;
    let dir = parent.join(&name);
    check_replaceable(&dir, known)?;
    let missing = first_missing(&parent);
    fs::create_dir_all(&parent).map_err(|e| at(&parent, "cannot create directory", e))?;
    clean_stale(&parent, &name);
    let temp = sibling(&parent, &name, "tmp");
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(temp.clone());
    let result = write_folder(&temp, &split, threads, render, write).and_then(|()| {
        // The swap runs under the lock [`remove_pending`] takes, so that a signal cannot remove
        // the folder while it is being swapped in (the emptied folder would become the results).
        let mut pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        let swapped = swap_in(&temp, &dir, &parent, &name);
        if swapped.is_ok() {
            pending.retain(|p| *p != temp);
        }
        swapped
    });
    if result.is_err() {
        let mut pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        let _ = fs::remove_dir_all(&temp);
        if let Some(created) = missing {
            let _ = fs::remove_dir_all(created);
        }
        pending.retain(|p| *p != temp);
    }
    result
}

/// Creates the folder `temp` and writes every file into it, flushed to disk.
fn write_folder<C: AsRef<[u8]>>(
    temp: &Path,
    split: &[(Option<&str>, &str)],
    threads: usize,
    render: impl Fn(usize) -> io::Result<C> + Sync,
    write: impl Fn(&Path, &[u8]) -> io::Result<()> + Sync,
) -> io::Result<()> {
    fs::create_dir(temp).map_err(|e| at(temp, "cannot create directory", e))?;
    let mut subdirs: Vec<&str> = split.iter().filter_map(|(sub, _)| *sub).collect();
    subdirs.sort_unstable();
    subdirs.dedup();
    for sub in &subdirs {
        let path = temp.join(sub);
        fs::create_dir(&path).map_err(|e| at(&path, "cannot create directory", e))?;
    }
    let failed = AtomicBool::new(false);
    let indices: Vec<usize> = (0..split.len()).collect();
    let written = parallel::map(&indices, threads, |&i| {
        if failed.load(Ordering::Relaxed) {
            return Ok(());
        }
        let (sub, file) = split[i];
        let folder = sub.map_or_else(|| temp.to_path_buf(), |s| temp.join(s));
        let result = render(i).and_then(|contents| write(&folder.join(file), contents.as_ref()));
        if result.is_err() {
            failed.store(true, Ordering::Relaxed);
        }
        result
    });
    written.into_iter().collect::<io::Result<Vec<()>>>()?;
    // The folders' entries reach the disk before the swap makes them the results.
    for folder in std::iter::once(temp.to_path_buf()).chain(subdirs.iter().map(|s| temp.join(s))) {
        File::open(&folder)
            .and_then(|f| f.sync_all())
            .map_err(|e| at(&folder, "cannot flush", e))?;
    }
    Ok(())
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
        write_outputs_with(dir, &names, &names, 1, |i| Ok(files[i].1), write)
    }

    /// A writer whose third call half-writes its file, then fails as a full disk would.
    fn flaky(calls: &AtomicU64) -> impl Fn(&Path, &[u8]) -> io::Result<()> + Sync + '_ {
        move |path: &Path, contents: &[u8]| {
            if calls.fetch_add(1, Ordering::Relaxed) == 2 {
                fs::write(path, &contents[..1])?;
                return Err(at(path, "cannot write", io::Error::other("disk full")));
            }
            write_temp(path, contents)
        }
    }

    #[test]
    fn the_folder_holds_exactly_the_last_run() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out/nested");
        let files = [
            ("a.csv", "x\n1\n"),
            ("b.json", "{}"),
            ("plots/p.svg", "<svg/>"),
        ];
        write_outputs(&dir, &files).unwrap();
        assert_eq!(listing(&dir), ["a.csv", "b.json", "plots"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "x\n1\n");
        // A second run without b.json and the plot: neither is left from the first.
        let names = ["a.csv", "b.json", "plots/p.svg"];
        write_rendered(&dir, &["a.csv"], &names, |_| Ok("y\n")).unwrap();
        assert_eq!(listing(&dir), ["a.csv"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "y\n");
        assert_eq!(
            listing(&tmp.path().join("out")),
            ["nested"],
            "no temporaries"
        );
    }

    #[test]
    fn a_failed_write_keeps_the_earlier_run_and_creates_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        write_outputs(&dir, &[("a.csv", "old"), ("plots/p.svg", "old")]).unwrap();
        let calls = AtomicU64::new(0);
        let files = [("a.csv", "new a"), ("plots/p.svg", "p"), ("c.json", "{}")];
        let err = write_in_order(&dir, &files, flaky(&calls)).unwrap_err();
        assert!(err.to_string().contains("c.json"), "{err}");
        assert_eq!(listing(tmp.path()), ["run"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
        // Into a new folder under missing parents: nothing at all is created.
        calls.store(0, Ordering::Relaxed);
        let fresh = tmp.path().join("new/deeper/run");
        write_in_order(&fresh, &files, flaky(&calls)).unwrap_err();
        assert_eq!(listing(tmp.path()), ["run"]);
    }

    #[test]
    fn a_failing_render_writes_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let names = ["a.csv", "plots/p.svg", "b.csv", "plots/q.svg"];
        let err = write_rendered(&dir, &names, &names, |i| match i {
            2 => Err(io::Error::other("cannot draw a plot")),
            _ => Ok(format!("new {i}")),
        })
        .unwrap_err();
        assert!(err.to_string().contains("cannot draw"), "{err}");
        assert!(listing(tmp.path()).is_empty());
        write_rendered(&dir, &names, &names, |i| Ok(format!("new {i}"))).unwrap();
        assert_eq!(listing(&dir), ["a.csv", "b.csv", "plots"]);
        assert_eq!(listing(&dir.join("plots")), ["p.svg", "q.svg"]);
    }

    #[test]
    fn a_folder_with_other_files_is_refused_not_replaced() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("documents");
        fs::create_dir(&dir).unwrap();
        fs::write(dir.join("thesis.tex"), "precious").unwrap();
        let err = write_outputs(&dir, &[("a.csv", "1")]).unwrap_err();
        assert!(err.to_string().contains("thesis.tex"), "{err}");
        assert_eq!(listing(&dir), ["thesis.tex"]);
        assert_eq!(listing(tmp.path()), ["documents"]);
        // A file where the folder would go is refused too.
        let file = tmp.path().join("plain_file");
        fs::write(&file, "x").unwrap();
        let err = write_outputs(&file, &[("a.csv", "1")]).unwrap_err();
        assert!(err.to_string().contains("plain_file"), "{err}");
        let err = write_outputs(&file.join("sub"), &[("a.csv", "1")]).unwrap_err();
        assert!(err.to_string().contains("plain_file"), "{err}");
    }

    #[test]
    fn leftovers_of_a_killed_writer_are_cleaned_by_the_next_run() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        write_outputs(&dir, &[("a.csv", "old")]).unwrap();
        // A PID no process has (above the kernel's pid_max).
        let dead = 4_194_305;
        fs::create_dir(tmp.path().join(format!(".run.tmp-{dead}-0"))).unwrap();
        fs::write(tmp.path().join(format!(".run.tmp-{dead}-0/a.csv")), "half").unwrap();
        write_outputs(&dir, &[("a.csv", "new")]).unwrap();
        assert_eq!(listing(tmp.path()), ["run"]);
        // An earlier run set aside by a writer killed between its two renames comes back.
        fs::rename(&dir, tmp.path().join(format!(".run.old-{dead}-1"))).unwrap();
        clean_stale(tmp.path(), "run");
        assert_eq!(listing(tmp.path()), ["run"]);
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "new");
    }

    #[test]
    fn pending_temporaries_are_removed_on_request() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let seen = Mutex::new(Vec::new());
        write_rendered(&dir, &["a.csv"], &["a.csv"], |_| {
            // While the file renders, its temporary folder is pending.
            let pending = PENDING.lock().unwrap().clone();
            seen.lock().unwrap().extend(pending);
            Ok("1")
        })
        .unwrap();
        let seen = seen.into_inner().unwrap();
        assert!(seen.iter().any(|p| p.starts_with(tmp.path())), "{seen:?}");
        assert!(
            PENDING
                .lock()
                .unwrap()
                .iter()
                .all(|p| !p.starts_with(tmp.path()))
        );
        // `remove_pending` itself would also remove the temporaries of tests running beside
        // this one in the process; the SIGINT test in tests/reliability.rs runs it for real.
        assert_eq!(listing(tmp.path()), ["run"]);
    }

    #[test]
    fn other_subdirectories_and_deeper_names_are_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        for bad in [
            "other/a.svg",
            "plots/",
            "plots/..",
            "plots/sub/a.svg",
            "plots\\a.svg",
            "/plots/a.svg",
            "./plots/a.svg",
            "plots//a.svg",
            "../x.csv",
        ] {
            let err = write_outputs(&dir, &[("a.csv", "1"), (bad, "x")]).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::InvalidInput, "{bad}");
            assert!(err.to_string().contains(bad), "{err}");
        }
        assert!(listing(tmp.path()).is_empty());
    }
}
