//! Reading the files a user names — problem files, robot models and the files they include,
//! meshes, `--q-file`s: regular files only, at most a stated number of bytes, and (for text)
//! valid UTF-8.
//!
//! `std::fs::read` would read `/dev/zero` or `/dev/urandom` until memory runs out, block forever
//! on a FIFO nobody writes to, and say only "stream did not contain valid UTF-8" about a file in
//! another encoding. Here the file is opened without blocking (`O_NONBLOCK`, which regular files
//! ignore), refused unless it is a regular file, refused when its size exceeds the caller's
//! limit, and read through `take(limit + 1)` so that a file that grows while it is read (or a
//! `/proc` file that reports no size) cannot get past the limit either.

use std::fmt;
use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

use crate::diagnostic::Diagnostic;

/// Why a file could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// Opening or reading failed (not found, permission denied, …).
    Io(io::Error),
    /// The path names something other than a regular file.
    NotAFile(&'static str),
    /// The file holds more than `limit` bytes.
    TooLarge { limit: u64 },
    /// The text is not UTF-8: the first bad byte is at 1-based `line` and `column` (in
    /// characters), byte offset `offset`.
    NotUtf8 {
        line: u32,
        column: u32,
        offset: usize,
    },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "cannot read the file: {e}"),
            ReadError::NotAFile(what) => {
                write!(f, "cannot read the file: it is {what}, not a regular file")
            }
            ReadError::TooLarge { limit } => write!(
                f,
                "cannot read the file: it is larger than {}, the most trajopt reads for it",
                bytes(*limit)
            ),
            ReadError::NotUtf8 { offset, .. } => {
                write!(f, "the file is not valid UTF-8 text (byte {offset})")
            }
        }
    }
}

impl ReadError {
    /// What would fix it.
    pub fn hint(&self) -> &'static str {
        match self {
            ReadError::Io(e) if e.kind() == io::ErrorKind::NotFound => "check the path",
            ReadError::Io(e) if e.kind() == io::ErrorKind::PermissionDenied => {
                "make the file readable"
            }
            ReadError::Io(_) => "check that the path names a readable file",
            ReadError::NotAFile(_) => {
                "name a regular file (write the output of a pipe or device to a file first)"
            }
            ReadError::TooLarge { .. } => {
                "check that this is the file you meant; a larger file is refused so that a wrong \
                 path cannot exhaust the memory"
            }
            ReadError::NotUtf8 { .. } => "save the file as UTF-8 text",
        }
    }

    /// Whether the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, ReadError::Io(e) if e.kind() == io::ErrorKind::NotFound)
    }

    /// The message about `file` (a `what`: "problem file", "file"), positioned at the first
    /// invalid byte for [`ReadError::NotUtf8`], with [`ReadError::hint`].
    pub fn diagnostic(&self, file: &Path, what: &str) -> Diagnostic {
        let message = self
            .to_string()
            .replacen("the file", &format!("the {what}"), 1);
        let d = Diagnostic::new(file, message).with_hint(self.hint());
        match self {
            ReadError::NotUtf8 { line, column, .. } => d.at(*line, *column),
            _ => d,
        }
    }
}

/// `n` bytes as the largest whole binary unit, e.g. `64 MiB`.
fn bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 20 && n % (1 << 20) == 0 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n % (1 << 10) == 0 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

/// Opens `path` for reading without blocking on a FIFO.
fn open(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// What a file that is not a regular file is.
fn kind_of(metadata: &std::fs::Metadata) -> &'static str {
    let kind = metadata.file_type();
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// The bytes of the regular file at `path`, at most `limit` of them.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let file = open(path).map_err(ReadError::Io)?;
    let metadata = file.metadata().map_err(ReadError::Io)?;
    if !metadata.is_file() {
        return Err(ReadError::NotAFile(kind_of(&metadata)));
    }
    if metadata.len() > limit {
        return Err(ReadError::TooLarge { limit });
    }
    let capacity = usize::try_from(metadata.len()).unwrap_or(0);
    let mut bytes = Vec::with_capacity(capacity);
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(bytes)
}

/// The text of the regular file at `path`, at most `limit` bytes of UTF-8.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    let bytes = read_bytes(path, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let valid = &e.as_bytes()[..offset];
        // The valid prefix is UTF-8, so its lines and characters can be counted.
        let before = std::str::from_utf8(valid).unwrap_or_default();
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        let clamp = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        ReadError::NotUtf8 {
            line: clamp(line),
            column: clamp(column),
            offset,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_regular_files_up_to_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        std::fs::write(&path, "héllo\n").unwrap();
        assert_eq!(read_text(&path, 7).unwrap(), "héllo\n");
        assert!(matches!(
            read_text(&path, 6),
            Err(ReadError::TooLarge { limit: 6 })
        ));
        let missing = read_text(&dir.path().join("none"), 10).unwrap_err();
        assert!(missing.is_not_found());
        assert_eq!(missing.hint(), "check the path");
    }

    #[test]
    fn invalid_utf8_is_reported_at_its_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.toml");
        std::fs::write(&path, b"a = 1\nb\xc3\xa9 = \xff\n").unwrap();
        let e = read_text(&path, 100).unwrap_err();
        let d = e.diagnostic(&path, "file");
        assert_eq!(d.position, Some((2, 6)));
        assert!(d.message.contains("not valid UTF-8"), "{d}");
        assert_eq!(d.hint.as_deref(), Some("save the file as UTF-8 text"));
    }

    #[test]
    fn directories_devices_and_fifos_are_refused_without_reading() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_text(dir.path(), 10).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_bytes(Path::new("/dev/zero"), 10).unwrap_err();
            assert!(e.to_string().contains("a device"), "{e}");
            let fifo = dir.path().join("fifo");
            let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
            // SAFETY: mkfifo reads a NUL-terminated path and nothing else.
            assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
            let e = read_bytes(&fifo, 10).unwrap_err();
            assert!(e.to_string().contains("FIFO"), "{e}");
        }
    }

    #[test]
    fn sizes_are_written_in_binary_units() {
        assert_eq!(bytes(4 << 20), "4 MiB");
        assert_eq!(bytes(64 << 10), "64 KiB");
        assert_eq!(bytes(1000), "1000 bytes");
    }
}
