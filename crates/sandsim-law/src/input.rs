//! What users give, read and shown safely: only regular files are read (a
//! FIFO, a device such as `/dev/zero` or a folder is refused before
//! reading, so no file can hang or exhaust the program), and only up to a
//! size limit; foreign messages, names and lists are cut to one sane line.
//! The crates above this one read their scenes, URDFs and meshes through
//! here.

use std::io::Read;
use std::path::Path;

/// Largest scene file read, bytes (16 MiB: a scene is a few kB).
pub const SCENE_BYTES_MAX: u64 = 16 << 20;
/// Largest URDF file read, bytes (64 MiB: large robots' URDFs are a few MB).
pub const URDF_BYTES_MAX: u64 = 64 << 20;
/// Largest mesh file read, bytes (512 MiB: ten million binary STL facets).
pub const MESH_BYTES_MAX: u64 = 512 << 20;

/// The bytes of the regular file `path`, refusing anything else and any
/// file of more than `limit` bytes (also one that grows past it while it
/// is read). The errors' messages are one line and do not repeat the path.
///
/// ```
/// use sandsim_law::input::read_bounded;
/// let e = read_bounded(std::path::Path::new("/dev/null"), 10).unwrap_err();
/// assert_eq!(e.to_string(), "not a regular file (a device)");
/// ```
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    let kind = meta.file_type();
    if !kind.is_file() {
        let what = if kind.is_dir() {
            "a folder"
        } else if is_fifo(&kind) {
            "a FIFO"
        } else {
            "a device"
        };
        return Err(std::io::Error::other(format!(
            "not a regular file ({what})"
        )));
    }
    let too_large = |size: u64| {
        std::io::Error::other(format!(
            "{size} bytes, more than the {limit} bytes read at most"
        ))
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

#[cfg(unix)]
fn is_fifo(kind: &std::fs::FileType) -> bool {
    std::os::unix::fs::FileTypeExt::is_fifo(kind)
}

#[cfg(not(unix))]
fn is_fifo(_: &std::fs::FileType) -> bool {
    false
}

/// `bytes` as UTF-8 text, or a one-line message giving the line and byte
/// where the first invalid sequence starts.
///
/// ```
/// let e = sandsim_law::input::utf8(b"a = 1\nb = \"\xff\"\n".to_vec()).unwrap_err();
/// assert_eq!(e, "invalid UTF-8 at line 2, byte 11");
/// ```
pub fn utf8(bytes: Vec<u8>) -> Result<String, String> {
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
        format!("invalid UTF-8 at line {line}, byte {at}")
    })
}

/// A foreign message (a parser's, a compiler's) on one line: its lines
/// joined with "; ", runs of white space made one space.
///
/// ```
/// let m = sandsim_law::input::one_line("regex parse error:\n    (\n    ^\nerror: unclosed group");
/// assert_eq!(m, "regex parse error:; (; ^; error: unclosed group");
/// ```
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A name as messages show it: whole up to 64 characters, else its first
/// 48 and its length (so that a 1 MB name does not fill a terminal).
///
/// ```
/// assert_eq!(sandsim_law::input::shown("foot"), "\"foot\"");
/// let long = "x".repeat(300);
/// assert_eq!(sandsim_law::input::shown(&long), format!("\"{}...\" (300 characters)", "x".repeat(48)));
/// ```
pub fn shown(name: &str) -> String {
    let count = name.chars().count();
    if count <= 64 {
        format!("{name:?}")
    } else {
        format!("{:?} ({count} characters)", cut(name))
    }
}

/// `name` whole up to 64 characters, else its first 48 and "...".
fn cut(name: &str) -> String {
    if name.chars().count() <= 64 {
        name.to_string()
    } else {
        name.chars().take(48).collect::<String>() + "..."
    }
}

/// A number for a message: plain when readable, scientific otherwise.
///
/// ```
/// use sandsim_law::input::number;
/// assert_eq!((number(0.25), number(1e308), number(-3e-9)), ("0.25".into(), "1e308".into(), "-3e-9".into()));
/// ```
pub fn number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Names as messages list them: comma-separated, at most 12 (then how many
/// more), each as [`shown`] gives it but unquoted.
///
/// ```
/// let names: Vec<String> = (0..14).map(|i| format!("l{i}")).collect();
/// let list = sandsim_law::input::listed(names.iter().map(String::as_str));
/// assert_eq!(list, "l0, l1, l2, l3, l4, l5, l6, l7, l8, l9, l10, l11 and 2 more");
/// ```
pub fn listed<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.into_iter().collect();
    let mut list = names
        .iter()
        .take(12)
        .map(|n| cut(n))
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > 12 {
        list += &format!(" and {} more", names.len() - 12);
    }
    list
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_and_a_fifo_are_refused_before_reading() {
        let dir = std::env::temp_dir().join(format!("sandsim_files_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e = read_bounded(&dir, 10).unwrap_err();
        assert_eq!(e.to_string(), "not a regular file (a folder)");
        #[cfg(unix)]
        {
            let fifo = dir.join("pipe");
            let status = std::process::Command::new("mkfifo").arg(&fifo).status();
            if status.is_ok_and(|s| s.success()) {
                // Opening a FIFO for reading would block until a writer comes.
                let e = read_bounded(&fifo, 10).unwrap_err();
                assert_eq!(e.to_string(), "not a regular file (a FIFO)");
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_over_the_limit_is_refused_and_one_at_it_read() {
        let file = std::env::temp_dir().join(format!("sandsim_limit_{}", std::process::id()));
        std::fs::write(&file, b"0123456789").unwrap();
        assert_eq!(read_bounded(&file, 10).unwrap(), b"0123456789");
        let e = read_bounded(&file, 9).unwrap_err();
        assert_eq!(
            e.to_string(),
            "10 bytes, more than the 9 bytes read at most"
        );
        std::fs::remove_file(&file).unwrap();
    }
}
