//! A run's output folder, written all or nothing: the folder is checked
//! before the run (so that an unusable one is found before the simulation,
//! not after it), every file is written under a temporary name and renamed
//! into place only once all of them are complete (a failure while writing
//! leaves the earlier files as they were; the renames, within one folder,
//! take microseconds), and a manifest lists the run's own files, so that the
//! files of an earlier run that this one does not write are removed and no
//! one else's file is touched.

use std::path::{Path, PathBuf};

/// A file of a recording could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot {what} {}: {reason}", path.display())]
pub struct WriteError {
    /// `create` (a folder), `write in` (a folder that takes no file) or
    /// `write` (a file).
    pub what: &'static str,
    /// The path.
    pub path: PathBuf,
    /// Why (in the message, not a separate cause: printed once).
    pub reason: std::io::Error,
}

/// The file in an output folder that lists the run's files, one per line.
pub const MANIFEST: &str = "manifest.txt";

/// What marks a staged file's name, before the staging process's id.
const PARTIAL: &str = ".sandsim-partial-";

/// First line of the manifest.
const MANIFEST_HEADER: &str = "# the files of the sandsim run that wrote this folder";

/// An output folder being written: files are staged with
/// [`Outputs::stage`] (or [`Outputs::path_for`] for writers that take a
/// path) and appear only at [`Outputs::commit`]. Dropped without a commit,
/// it removes what it staged and leaves the folder as it was (removing it
/// again if `open` created it).
///
/// ```
/// let out = std::env::temp_dir().join(format!("sandsim_outputs_doc_{}", std::process::id()));
/// let mut files = sandsim_scene::Outputs::open(&out)?;
/// files.stage("a.csv", "x\n1\n")?;
/// assert!(!out.join("a.csv").exists()); // not before the commit
/// files.commit()?;
/// assert_eq!(std::fs::read_to_string(out.join("a.csv"))?, "x\n1\n");
/// assert_eq!(std::fs::read_to_string(out.join("manifest.txt"))?.lines().last(), Some("a.csv"));
/// # std::fs::remove_dir_all(&out)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Outputs {
    dir: PathBuf,
    /// Final names of the staged files, in staging order.
    names: Vec<String>,
    committed: bool,
    /// Whether the commit writes a manifest and removes the files of the
    /// previous one that this run did not write (not in a shared folder).
    owned: bool,
    /// The folders `open` created, innermost first: removed again (if
    /// empty) when it is dropped without a commit (not in a shared folder,
    /// which another command may be writing into).
    created: Vec<PathBuf>,
}

impl Outputs {
    /// Creates `dir` if need be and checks that a file can be written in
    /// it (a probe file, removed at once).
    ///
    /// # Errors
    /// [`WriteError`] naming `dir` when it cannot be created or written.
    pub fn open(dir: &Path) -> Result<Outputs, WriteError> {
        Outputs::open_with(dir, true)
    }

    /// A folder that several commands write into (the three figures'
    /// `out/figures`, say): as [`Outputs::open`], but the commit only renames
    /// the staged files into place; it writes no manifest and removes no
    /// other file.
    ///
    /// # Errors
    /// [`WriteError`] naming `dir` when it cannot be created or written.
    pub fn open_shared(dir: &Path) -> Result<Outputs, WriteError> {
        Outputs::open_with(dir, false)
    }

    fn open_with(dir: &Path, owned: bool) -> Result<Outputs, WriteError> {
        let fail = |what, reason| WriteError {
            what,
            path: dir.to_path_buf(),
            reason,
        };
        // Each folder of the path made in turn, so that only those made
        // here are recorded (`a/../b` passes through `a` without making `b`).
        let mut created = Vec::new();
        let mut prefix = PathBuf::new();
        for part in dir.components() {
            prefix.push(part);
            match std::fs::create_dir(&prefix) {
                Ok(()) => created.push(prefix.clone()),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) if prefix.is_dir() => drop(e),
                Err(reason) => return Err(fail("create", reason)),
            }
        }
        if !owned {
            created.clear();
        }
        created.reverse();
        let probe = dir.join(format!(".sandsim-probe-{}", std::process::id()));
        std::fs::write(&probe, b"").map_err(|reason| fail("write in", reason))?;
        let _ = std::fs::remove_file(&probe);
        remove_orphans(dir);
        Ok(Outputs {
            dir: dir.to_path_buf(),
            names: Vec::new(),
            committed: false,
            owned,
            created,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The temporary path to write the file `name` to (it is renamed to
    /// `name` at the commit); registers `name`.
    ///
    /// # Errors
    /// [`WriteError`] when `name` is not a plain file name, is the
    /// manifest's, or was staged already (two outputs of one name would
    /// overwrite each other).
    pub fn path_for(&mut self, name: &str) -> Result<PathBuf, WriteError> {
        let plain = Path::new(name).file_name().is_some_and(|f| f == name) && !name.contains('\n');
        if !plain || name == MANIFEST || self.names.iter().any(|n| n == name) {
            return Err(WriteError {
                what: "write",
                path: self.dir.join(name),
                reason: std::io::Error::other(
                    "another output of the run has this name (rename a body or robot)",
                ),
            });
        }
        self.names.push(name.to_string());
        Ok(self.temporary(name))
    }

    /// Writes `text` as the file `name` (staged until the commit).
    ///
    /// # Errors
    /// [`WriteError`] naming the file.
    pub fn stage(&mut self, name: &str, text: impl AsRef<[u8]>) -> Result<PathBuf, WriteError> {
        let path = self.path_for(name)?;
        std::fs::write(&path, text).map_err(|reason| WriteError {
            what: "write",
            path: self.dir.join(name),
            reason,
        })?;
        Ok(self.dir.join(name))
    }

    /// Renames every staged file into place, writes the manifest and removes
    /// the files the previous manifest listed that this run did not write
    /// (in a shared folder, only the renames). Returns the files' final paths.
    ///
    /// # Errors
    /// [`WriteError`] when a rename or the manifest fails.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, WriteError> {
        if !self.owned {
            self.rename_all()?;
            return Ok(self.names.iter().map(|n| self.dir.join(n)).collect());
        }
        let previous = self.previous_files();
        let mut manifest = String::from(MANIFEST_HEADER) + "\n";
        for name in &self.names {
            manifest += name;
            manifest += "\n";
        }
        let manifest_tmp = self.temporary(MANIFEST);
        std::fs::write(&manifest_tmp, manifest).map_err(|reason| WriteError {
            what: "write",
            path: self.dir.join(MANIFEST),
            reason,
        })?;
        self.names.push(MANIFEST.to_string());
        self.rename_all()?;
        for old in previous.iter().filter(|old| !self.names.contains(old)) {
            let _ = std::fs::remove_file(self.dir.join(old));
        }
        self.names.pop();
        Ok(self.names.iter().map(|n| self.dir.join(n)).collect())
    }

    /// Renames every staged file into place; then the outputs are committed.
    fn rename_all(&mut self) -> Result<(), WriteError> {
        for name in &self.names {
            let path = self.dir.join(name);
            std::fs::rename(self.temporary(name), &path).map_err(|reason| WriteError {
                what: "write",
                path,
                reason,
            })?;
        }
        self.committed = true;
        Ok(())
    }

    fn temporary(&self, name: &str) -> PathBuf {
        self.dir
            .join(format!(".{name}{PARTIAL}{}", std::process::id()))
    }

    /// The plain file names of the folder's previous manifest (none if it
    /// has none): only names without a folder, so that a manifest edited by
    /// hand cannot point outside.
    fn previous_files(&self) -> Vec<String> {
        let Ok(text) = std::fs::read_to_string(self.dir.join(MANIFEST)) else {
            return Vec::new();
        };
        if text.lines().next() != Some(MANIFEST_HEADER) {
            return Vec::new();
        }
        text.lines()
            .skip(1)
            .filter(|l| {
                !l.is_empty() && Path::new(l).file_name().is_some_and(|f| f == *l) && *l != MANIFEST
            })
            .map(str::to_string)
            .collect()
    }
}

/// Removes the staged files of runs that were killed before their commit
/// (`.NAME.sandsim-partial-PID` of a process that no longer exists; Linux
/// only, where /proc tells).
fn remove_orphans(dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let pid = name
            .strip_prefix('.')
            .and_then(|n| n.rsplit_once(PARTIAL))
            .map(|(_, pid)| pid);
        if let Some(pid) = pid.filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit())) {
            if !Path::new("/proc").join(pid).exists() {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        if !self.committed {
            for name in &self.names {
                let _ = std::fs::remove_file(self.temporary(name));
            }
            let _ = std::fs::remove_file(self.temporary(MANIFEST));
            // Nothing written: not even the folders.
            for folder in &self.created {
                if std::fs::remove_dir(folder).is_err() {
                    break;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("sandsim_outputs_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_run_replaces_its_own_earlier_files_and_leaves_others() {
        let dir = folder("replace");
        let mut first = Outputs::open(&dir).unwrap();
        first.stage("a.csv", "1").unwrap();
        first.stage("b.csv", "1").unwrap();
        // Two outputs of one name, or one that is not a plain name, refused.
        assert!(first.stage("a.csv", "again").is_err());
        assert!(first.stage("../x.csv", "out").is_err());
        assert!(first.stage(MANIFEST, "fake").is_err());
        first.commit().unwrap();
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        let mut second = Outputs::open(&dir).unwrap();
        second.stage("a.csv", "2").unwrap();
        second.commit().unwrap();
        // b.csv was the earlier run's and not this one's; notes.txt no run's.
        assert_eq!(listing(&dir), ["a.csv", "manifest.txt", "notes.txt"]);
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "2");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_run_that_fails_before_its_commit_leaves_the_earlier_files() {
        let dir = folder("fail");
        let mut first = Outputs::open(&dir).unwrap();
        first.stage("a.csv", "1").unwrap();
        first.commit().unwrap();
        let before = listing(&dir);
        {
            let mut second = Outputs::open(&dir).unwrap();
            second.stage("a.csv", "2").unwrap();
            second.stage("c.csv", "2").unwrap();
            // dropped: the run failed
        }
        assert_eq!(listing(&dir), before);
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "1");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_manifest_edited_to_point_elsewhere_removes_nothing_there() {
        let dir = folder("escape");
        let outside = folder("escape_target");
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(outside.join("keep.txt"), "x").unwrap();
        std::fs::create_dir_all(&dir).unwrap();
        let manifest = format!(
            "{MANIFEST_HEADER}\n{}\n../x.txt\n",
            outside.join("keep.txt").display()
        );
        std::fs::write(dir.join(MANIFEST), manifest).unwrap();
        Outputs::open(&dir).unwrap().commit().unwrap();
        assert!(outside.join("keep.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
        std::fs::remove_dir_all(&outside).unwrap();
    }

    #[test]
    fn a_shared_folder_keeps_every_commands_files() {
        let dir = folder("shared");
        let mut first = Outputs::open_shared(&dir).unwrap();
        first.stage("figure1.json", "1").unwrap();
        first.commit().unwrap();
        let mut second = Outputs::open_shared(&dir).unwrap();
        second.stage("figure2.json", "2").unwrap();
        assert!(!dir.join("figure2.json").exists(), "not before the commit");
        second.commit().unwrap();
        // No manifest, and the first command's file kept.
        assert_eq!(listing(&dir), ["figure1.json", "figure2.json"]);
        {
            let mut failed = Outputs::open_shared(&dir).unwrap();
            failed.stage("figure1.json", "again").unwrap();
        }
        // A failed command leaves a shared folder it created: another may
        // be writing into it.
        {
            let mut failed = Outputs::open_shared(&dir.join("a/b")).unwrap();
            failed.stage("figure3.json", "3").unwrap();
        }
        assert!(dir.join("a/b").is_dir());
        assert_eq!(
            std::fs::read_to_string(dir.join("figure1.json")).unwrap(),
            "1"
        );
        assert_eq!(listing(&dir), ["a", "figure1.json", "figure2.json"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_run_removes_only_the_folders_it_made() {
        let dir = folder("made");
        std::fs::create_dir_all(dir.join("empty")).unwrap();
        {
            // Through `new/..`: `new` and `sub` are made here, `empty` is not.
            let mut failed = Outputs::open(&dir.join("new/../empty/sub")).unwrap();
            failed.stage("a.csv", "1").unwrap();
        }
        assert_eq!(listing(&dir), ["empty"]);
        assert!(listing(&dir.join("empty")).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_unusable_folder_is_refused_at_open() {
        let dir = folder("unusable");
        std::fs::write(&dir, "a file, not a folder").unwrap();
        let e = Outputs::open(&dir.join("out")).unwrap_err();
        assert_eq!(e.what, "create");
        std::fs::remove_file(&dir).unwrap();
    }
}
