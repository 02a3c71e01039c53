//! The output folder of a run, written whole or not at all.
//!
//! A run writes into a fresh folder beside `--out`, `<out>.partial-<pid>` (same parent, so the
//! final rename stays on one filesystem), and only when every file is written does
//! [`OutDir::commit`] replace `--out` with it: the previous folder is moved aside, the new one
//! renamed into its place, the old one removed. An old `summary.json` never sits beside new
//! files, and two runs into one `--out` cannot interleave (the later rename wins whole). A run
//! that fails removes its partial folder ([`Drop`]) and leaves the previous `--out` as it was;
//! one that is killed leaves `<out>.partial-<pid>`, named as what it is.
//!
//! Replacing a folder as a whole must not destroy anything but a previous run's outputs:
//! [`OutDir::prepare`] refuses an `--out` that is a file, that holds the current directory,
//! that holds one of the run's input files, or that is a non-empty folder without a
//! `summary.json` (not a critvel output folder).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};

/// The output folder of one run: where it is written (`partial`) and what it replaces.
pub struct OutDir {
    /// `--out` as given, for messages and reports.
    shown: PathBuf,
    /// The folder replaced on commit (`--out`, with symbolic links resolved when it exists).
    target: PathBuf,
    /// The folder the run writes into.
    partial: PathBuf,
    /// Whether `partial` has been created (and is ours to remove).
    created: bool,
}

impl OutDir {
    /// Checks that `out` may be replaced by this run's outputs without losing anything else:
    /// `inputs` are the run's input files (`(key, path)`: `("case file", ...)`,
    /// `("screen.sites", ...)`), none of which may lie inside `out`. Creates nothing.
    pub fn prepare(out: &Path, inputs: &[(&str, PathBuf)]) -> Result<Self> {
        Self::prepare_reading(out, inputs, &[])
    }

    /// [`Self::prepare`] for a run that also reads `folders` (`(what, path)`: the compared
    /// folders, the folder a run resumes from): `out` may not lie inside any of them (it would
    /// write into a folder it reads; issue 29: `compare a b --out a/sub`). `out` equal to one
    /// is left to the caller (compare refuses it as holding an input, a resume in place is
    /// allowed).
    pub fn prepare_reading(
        out: &Path,
        inputs: &[(&str, PathBuf)],
        folders: &[(&str, PathBuf)],
    ) -> Result<Self> {
        let resolved = resolve(out);
        for (what, folder) in folders {
            if let Ok(f) = std::fs::canonicalize(folder) {
                if resolved != f && resolved.starts_with(&f) {
                    bail!(
                        "--out {} lies inside the {what} {}, which this run reads: choose an \
                         --out outside it",
                        out.display(),
                        folder.display()
                    );
                }
            }
        }
        let shown = out.to_path_buf();
        let target = match std::fs::symlink_metadata(out) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => out.to_path_buf(),
            Err(e) => bail!("output folder {}: {e}", out.display()),
            Ok(_) => {
                let real = std::fs::canonicalize(out)
                    .with_context(|| format!("output folder {}", out.display()))?;
                if !real.is_dir() {
                    bail!(
                        "--out {} is not a folder: give a folder (it is replaced as a whole \
                         by this run's outputs)",
                        out.display()
                    );
                }
                check_replaceable(out, &real, inputs)?;
                real
            }
        };
        let (Some(parent), Some(name)) = (target.parent(), target.file_name()) else {
            bail!(
                "--out {}: give a folder by its name (it is replaced as a whole by this run's \
                 outputs)",
                out.display()
            );
        };
        let parent = if parent.as_os_str().is_empty() {
            Path::new(".")
        } else {
            parent
        };
        let mut partial_name = name.to_os_string();
        partial_name.push(format!(".partial-{}", std::process::id()));
        Ok(Self {
            shown,
            partial: parent.join(partial_name),
            target,
            created: false,
        })
    }

    /// `--out` as given on the command line (for reports: where the outputs will be).
    pub fn shown(&self) -> &Path {
        &self.shown
    }

    /// Creates the folder the run writes into (and `--out`'s parent folders) and returns it.
    pub fn create(&mut self) -> Result<PathBuf> {
        if !self.created {
            if std::fs::symlink_metadata(&self.partial).is_ok() {
                // A folder of this name is a leftover of a killed run with the same process id.
                std::fs::remove_dir_all(&self.partial).with_context(|| {
                    format!("cannot remove the stale {}", self.partial.display())
                })?;
            }
            std::fs::create_dir_all(&self.partial).map_err(|e| {
                anyhow!(
                    "cannot create output folder {}: {e}",
                    self.partial.display()
                )
            })?;
            self.created = true;
        }
        Ok(self.partial.clone())
    }

    /// Replaces `--out` with the folder written (created if nothing was written yet).
    pub fn commit(mut self) -> Result<()> {
        self.create()?;
        let mut old_name = self.target.file_name().unwrap_or_default().to_os_string();
        old_name.push(format!(".old-{}", std::process::id()));
        let old = self.target.with_file_name(old_name);
        if std::fs::symlink_metadata(&old).is_ok() {
            // A leftover of a killed run with the same process id.
            std::fs::remove_dir_all(&old)
                .with_context(|| format!("cannot remove the stale {}", old.display()))?;
        }
        let failed = format!(
            "cannot replace output folder {} with {}",
            self.shown.display(),
            self.partial.display()
        );
        // A concurrent run may put its folder in place between the two renames: move that
        // aside too and try again (the later rename wins whole).
        for _ in 0..8 {
            let moved_aside = match std::fs::rename(&self.target, &old) {
                Ok(()) => true,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => false,
                Err(e) => bail!("{failed}: {e}"),
            };
            match std::fs::rename(&self.partial, &self.target) {
                Ok(()) => {
                    self.created = false;
                    if moved_aside {
                        remove_old(&old);
                    }
                    return Ok(());
                }
                Err(e) => {
                    let taken = std::fs::symlink_metadata(&self.target).is_ok();
                    if moved_aside {
                        if taken {
                            // Another run's newer folder is in place; ours replaces it next.
                            remove_old(&old);
                        } else {
                            // Put the previous outputs back where they were.
                            let _ = std::fs::rename(&old, &self.target);
                        }
                    }
                    if !taken {
                        bail!("{failed}: {e}");
                    }
                }
            }
        }
        bail!("{failed}: other runs keep writing it")
    }
}

/// Removes the previous outputs moved aside, warning when that fails.
fn remove_old(old: &Path) {
    if let Err(e) = std::fs::remove_dir_all(old) {
        super::eprint_line(&format!(
            "warning: cannot remove the previous outputs, moved to {}: {e}",
            old.display()
        ));
    }
}

impl Drop for OutDir {
    /// A run that did not commit removes what it wrote.
    fn drop(&mut self) {
        if self.created {
            if let Err(e) = std::fs::remove_dir_all(&self.partial) {
                super::eprint_line(&format!(
                    "warning: the incomplete outputs of this run are left in {}: {e}",
                    self.partial.display()
                ));
            }
        }
    }
}

/// `path` with its longest existing ancestor's symbolic links resolved (the rest appended as
/// given), relative to the current folder: where a folder not yet created will be.
fn resolve(path: &Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |c| c.join(path))
    };
    let mut rest = Vec::new();
    let mut head = absolute.as_path();
    loop {
        if let Ok(real) = std::fs::canonicalize(head) {
            return rest.iter().rev().fold(real, |p, c| p.join(c));
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                head = parent;
            }
            _ => return absolute,
        }
    }
}

/// Refuses an existing `--out` folder (`real`, canonical) whose replacement would destroy
/// anything but a previous run's outputs.
fn check_replaceable(out: &Path, real: &Path, inputs: &[(&str, PathBuf)]) -> Result<()> {
    for (key, path) in inputs {
        if let Ok(p) = std::fs::canonicalize(path) {
            if p.starts_with(real) {
                bail!(
                    "{key} {} is inside the output folder {}, which this run replaces as a \
                     whole: choose another --out",
                    path.display(),
                    out.display()
                );
            }
        }
    }
    if let Ok(cwd) = std::env::current_dir().and_then(std::fs::canonicalize) {
        if cwd.starts_with(real) {
            bail!(
                "--out {} holds the current folder, and this run replaces it as a whole: \
                 choose another --out",
                out.display()
            );
        }
    }
    let mut entries =
        std::fs::read_dir(real).with_context(|| format!("output folder {}", out.display()))?;
    if entries.next().is_some() && !real.join("summary.json").is_file() {
        bail!(
            "--out {} is a folder that does not hold critvel outputs (no summary.json), and \
             this run replaces it as a whole: choose another --out, or empty or remove it",
            out.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("critvel-out-dir-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_commit_replaces_the_folder_whole_and_a_drop_leaves_it_untouched() {
        let dir = scratch("commit");
        let out = dir.join("out");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("summary.json"), "old").unwrap();
        std::fs::write(out.join("stale.csv"), "old").unwrap();

        let mut failed = OutDir::prepare(&out, &[]).unwrap();
        let partial = failed.create().unwrap();
        std::fs::write(partial.join("summary.json"), "half").unwrap();
        drop(failed);
        assert!(!partial.exists());
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "old"
        );

        let mut run = OutDir::prepare(&out, &[]).unwrap();
        let partial = run.create().unwrap();
        std::fs::write(partial.join("summary.json"), "new").unwrap();
        run.commit().unwrap();
        assert!(!partial.exists());
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "new"
        );
        assert!(!out.join("stale.csv").exists());
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(left.len(), 1, "{left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn refuses_a_folder_that_is_not_an_output_folder_or_holds_an_input() {
        let dir = scratch("refuse");
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        let e = OutDir::prepare(&dir, &[]).err().unwrap().to_string();
        assert!(e.contains("no summary.json"), "{e}");
        std::fs::write(dir.join("summary.json"), "{}").unwrap();
        let inputs = [("screen.sites", dir.join("notes.txt"))];
        let e = OutDir::prepare(&dir, &inputs).err().unwrap().to_string();
        assert!(e.contains("screen.sites") && e.contains("notes.txt"), "{e}");
        let e = OutDir::prepare(&dir.join("notes.txt"), &[])
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("not a folder"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
