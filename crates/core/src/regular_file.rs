//! Reading input files that are regular files only: a FIFO, a device or a folder given where a
//! file is expected is refused before it is opened (opening a FIFO for reading blocks until a
//! writer comes, so `helinav plan --map fifo` would hang forever).

use std::io;
use std::path::Path;

/// The error for a path that exists but is not a regular file.
fn not_regular(kind: std::fs::FileType) -> io::Error {
    let what = if kind.is_dir() {
        "a folder"
    } else if kind.is_symlink() {
        "a dangling link"
    } else {
        "not a regular file (a FIFO, socket or device)"
    };
    io::Error::new(io::ErrorKind::InvalidInput, format!("is {what}"))
}

/// Checks that `path` is a regular file (following links) without opening it.
pub fn check_regular(path: &Path) -> io::Result<()> {
    let meta = std::fs::metadata(path)?;
    if meta.is_file() {
        Ok(())
    } else {
        Err(not_regular(meta.file_type()))
    }
}

/// `std::fs::read`, for regular files only.
pub fn read_regular(path: &Path) -> io::Result<Vec<u8>> {
    check_regular(path)?;
    std::fs::read(path)
}

/// `std::fs::read_to_string`, for regular files only.
pub fn read_regular_to_string(path: &Path) -> io::Result<String> {
    check_regular(path)?;
    std::fs::read_to_string(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_and_fifos_are_refused_files_are_read() {
        let dir = std::env::temp_dir().join(format!("helinav-regular-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("a.txt");
        std::fs::write(&f, "hello").unwrap();
        assert_eq!(read_regular_to_string(&f).unwrap(), "hello");
        assert_eq!(read_regular(&f).unwrap(), b"hello");
        let e = read_regular(&dir).unwrap_err();
        assert!(e.to_string().contains("folder"), "{e}");
        assert!(read_regular(&dir.join("missing")).is_err());
        #[cfg(unix)]
        {
            let fifo = dir.join("fifo");
            let ok = std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .is_ok_and(|s| s.success());
            if ok {
                // Returns at once (no writer would ever come).
                let e = read_regular(&fifo).unwrap_err();
                assert!(e.to_string().contains("FIFO"), "{e}");
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
