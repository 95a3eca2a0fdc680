//! File and stdout output.
//!
//! Files are written atomically: to a temporary file beside the destination, then renamed over
//! it, so a reader never sees a partial file. A destination that is a symbolic link is resolved
//! first (the whole chain), and the final target is replaced; the link itself stays. A
//! destination that exists but is not a regular file (a FIFO, a device, a socket, a folder) is
//! refused: renaming over it would replace the node instead of writing to it.
//!
//! [`check_destination`] runs the same checks without writing, so the subcommands can refuse a
//! bad destination before any work.

use ftofc_design_core::Error;
use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// `eprintln!` that ignores a failing stderr instead of panicking (see [`eprint`]).
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::output::eprint(format_args!("{}\n", format_args!($($arg)*)))
    };
}
pub(crate) use errln;

/// How many symbolic links a destination chain may hold (Linux's `MAXSYMLINKS`).
const MAX_SYMLINKS: usize = 40;

fn write_err(path: &Path, msg: String) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source: io::Error::other(msg),
    }
}

fn io_err(path: &Path, source: io::Error) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// The folder a file `path` lives in (`.` for a bare file name).
fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A name for the kind of a non-regular file.
fn kind_of(ft: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO";
        }
        if ft.is_char_device() {
            return "a character device";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_socket() {
            return "a socket";
        }
    }
    if ft.is_dir() {
        "a folder"
    } else if ft.is_file() {
        "a regular file"
    } else {
        "an unknown kind of file"
    }
}

/// Whether `e` says a path does not exist (or lies under a non-folder, so cannot exist).
fn missing(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::NotFound | io::ErrorKind::NotADirectory
    )
}

/// Follows the symbolic-link chain of `path`; returns the final target (which may not exist yet).
fn resolve(path: &Path) -> Result<PathBuf, Error> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_SYMLINKS {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&p).map_err(|e| io_err(path, e))?;
                p = if target.is_absolute() {
                    target
                } else {
                    parent_of(&p).join(target)
                };
            }
            Ok(_) => return Ok(p),
            // Missing, or under a path that is not a folder: reported by `check_destination`.
            Err(e) if missing(&e) => return Ok(p),
            Err(e) => return Err(io_err(path, e)),
        }
    }
    Err(write_err(
        path,
        format!("more than {MAX_SYMLINKS} levels of symbolic links"),
    ))
}

/// Checks that `path` can be written by [`write_atomic`] without writing anything: its folder
/// exists and is a folder, and the destination (after following symbolic links) either does not
/// exist or is a regular file. Returns the resolved destination.
///
/// `stdout_hint` names the option that prints the same output to stdout (e.g. `--json`), for
/// the message when the destination is not a regular file.
pub fn check_destination(path: &Path, stdout_hint: Option<&str>) -> Result<PathBuf, Error> {
    let target = resolve(path)?;
    let shown = if target == path {
        String::new()
    } else {
        format!(" (resolves to {})", target.display())
    };
    let late = match std::fs::symlink_metadata(&target) {
        Ok(m) if m.is_file() => None,
        Ok(m) => {
            let hint = match stdout_hint {
                Some(h) => format!("; to stream the output, write to stdout instead ({h})"),
                None => "; give the path of a regular file".to_string(),
            };
            return Err(write_err(
                path,
                format!(
                    "not a regular file{shown}: it is {}, and outputs are only written to regular files (atomically){hint}",
                    kind_of(m.file_type())
                ),
            ));
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        // Reported after the folder check, whose message is clearer (e.g. "not a folder").
        Err(e) => Some(e),
    };
    let dir = parent_of(&target);
    match std::fs::metadata(&dir) {
        Ok(m) if m.is_dir() => match late {
            None => Ok(target),
            Some(e) => Err(io_err(path, e)),
        },
        Ok(_) => Err(write_err(
            path,
            format!("{}{shown} is not a folder", dir.display()),
        )),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Err(write_err(
            path,
            format!("the folder {}{shown} does not exist", dir.display()),
        )),
        Err(e) => Err(io_err(path, e)),
    }
}

/// Whether `path` itself is a symbolic link (not followed).
fn is_link(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
}

/// Checks that `dir` can be used as an output folder without creating anything: it is a folder,
/// or it does not exist and its nearest existing ancestor is a folder (so it can be created). A
/// dangling symbolic link on the way is refused by name (creating the folder would fail with a
/// bare "File exists").
pub fn check_output_dir(dir: &Path) -> Result<(), Error> {
    let mut p = dir.to_path_buf();
    // The ancestor that stops the walk, named when it is not `dir` itself.
    let at = |p: &Path| {
        if p == dir {
            String::new()
        } else {
            format!("{}: ", p.display())
        }
    };
    loop {
        match std::fs::metadata(&p) {
            Ok(m) if m.is_dir() => return Ok(()),
            Ok(m) => {
                let what = at(&p);
                return Err(write_err(
                    dir,
                    format!(
                        "{what}not a directory (it is {}); the output folder must be a folder or a path that can be created",
                        kind_of(m.file_type())
                    ),
                ));
            }
            Err(e) if missing(&e) && is_link(&p) => {
                let to =
                    std::fs::read_link(&p).map_or_else(|_| "?".into(), |t| t.display().to_string());
                let what = at(&p);
                return Err(write_err(
                    dir,
                    format!(
                        "{what}a dangling symbolic link (to {to}, which does not exist); the output folder must be a folder or a path that can be created: remove the link or create its target"
                    ),
                ));
            }
            Err(e) if missing(&e) => match p.parent() {
                Some(up) if !up.as_os_str().is_empty() => p = up.to_path_buf(),
                // A relative path whose first component is missing: created in ".".
                _ => return Ok(()),
            },
            Err(e) => return Err(io_err(dir, e)),
        }
    }
}

/// Where a path leads once links and `..` are resolved: the canonical path (of the file, or of
/// its folder joined with its name when the file does not exist yet) and, when it exists, its
/// `(device, inode)`, so that two hard links to one file are recognised too.
struct Place {
    path: PathBuf,
    node: Option<(u64, u64)>,
}

impl Place {
    fn of(path: &Path) -> Place {
        let target = resolve(path).unwrap_or_else(|_| path.to_path_buf());
        let meta = std::fs::metadata(&target).ok();
        let canonical = std::fs::canonicalize(&target).ok().or_else(|| {
            let name = target.file_name()?;
            std::fs::canonicalize(parent_of(&target))
                .ok()
                .map(|d| d.join(name))
        });
        Place {
            path: canonical.unwrap_or(target),
            node: meta.as_ref().and_then(node_of),
        }
    }

    fn is(&self, other: &Place) -> bool {
        self.path == other.path || (self.node.is_some() && self.node == other.node)
    }
}

/// `(device, inode)` of a file (Unix only).
fn node_of(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        Some((meta.dev(), meta.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        None
    }
}

/// Refuses, before any work and before anything is written, a command whose output would
/// replace one of its inputs or another of its outputs: each of `outputs` is compared with every
/// input and every earlier output, as the same file after following symbolic links and `..`
/// (also when the output does not exist yet: its folder is resolved), or as hard links to one
/// file. Each entry is `(the option that names it, its path)`, e.g. `("--out", "gains.json")`,
/// `("SPEC", "spec.toml")`. `Err` is the exit code ([`EXIT_BAD_INPUT`], after the message
/// naming both options on stderr).
///
/// [`EXIT_BAD_INPUT`]: ftofc_design_core::error::EXIT_BAD_INPUT
pub(crate) fn refuse_clobber(
    inputs: &[(&str, &Path)],
    outputs: &[(&str, &Path)],
) -> Result<(), u8> {
    let places =
        |list: &[(&str, &Path)]| -> Vec<Place> { list.iter().map(|(_, p)| Place::of(p)).collect() };
    let (ins, outs) = (places(inputs), places(outputs));
    for (i, (name, path)) in outputs.iter().enumerate() {
        let earlier = inputs
            .iter()
            .zip(&ins)
            .map(|(entry, place)| (entry, place, "input"))
            .chain(
                outputs[..i]
                    .iter()
                    .zip(&outs)
                    .map(|(e, p)| (e, p, "output")),
            );
        for ((other, other_path), place, kind) in earlier {
            if !place.is(&outs[i]) {
                continue;
            }
            let shown = |p: &Path| p.display().to_string();
            let how = if place.path != outs[i].path {
                format!(
                    " ({} and {} are hard links to one file)",
                    shown(&outs[i].path),
                    shown(&place.path)
                )
            } else if shown(path) != shown(other_path) {
                format!(" (both lead to {})", shown(&place.path))
            } else {
                String::new()
            };
            errln!(
                "error: {name} {} is the same file as the {kind} {other} {}{how}: an output never replaces an input or another output of the same command; give them different paths (nothing was written)",
                shown(path),
                shown(other_path),
            );
            return Err(ftofc_design_core::error::EXIT_BAD_INPUT);
        }
    }
    Ok(())
}

/// Writes `contents` to `path` atomically (temp file in the same folder + rename).
///
/// A symbolic link is followed to its final target, which is replaced (the link stays); an
/// existing target keeps its permissions. A destination that is not a regular file, or whose
/// folder is missing, is refused with [`Error::Write`] and nothing is written.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), Error> {
    write_atomic_with(path, |w| w.write_all(contents))
}

/// [`write_atomic`] of what `write` produces, streamed into the temporary file (buffered), so a
/// large output needs no copy in memory. An error of `write` is reported as a write error of
/// `path`, and nothing is written. A Ctrl-C during the write removes the temporary file
/// ([`exit_interrupted`]).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), Error> {
    let target = check_destination(path, None)?;
    let dir = parent_of(&target);
    let file_name = target
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let perms = std::fs::metadata(&target).ok().map(|m| m.permissions());
    let (tmp, f) = create_temp(&dir, &file_name, path)?;
    let result = (|| {
        let mut out = io::BufWriter::new(f);
        write(&mut out)?;
        let f = out.into_inner().map_err(|e| e.into_error())?;
        if let Some(p) = perms {
            f.set_permissions(p)?;
        }
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, &target)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    forget_temp(&tmp);
    result.map_err(|e| io_err(path, e))
}

/// Temporary files being written, with the destination each one is for: what
/// [`exit_interrupted`] removes.
static PENDING: Mutex<Vec<(PathBuf, PathBuf)>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<(PathBuf, PathBuf)>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Creates a new temporary file for `file_name` in `dir` (`.NAME.PID.N.tmp`, the first free
/// `N`) and registers it, both under the registry's lock, so that [`exit_interrupted`] (which
/// holds the lock until the process ends) sees every temporary file that exists. Installs the
/// Ctrl-C handler first, so an interrupt during the write removes the file.
fn create_temp(dir: &Path, file_name: &str, shown: &Path) -> Result<(PathBuf, File), Error> {
    crate::progress::install_handler();
    let mut list = pending();
    let mut attempt = 0u32;
    loop {
        let tmp = dir.join(format!(".{file_name}.{}.{attempt}.tmp", std::process::id()));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => {
                list.push((tmp.clone(), shown.to_path_buf()));
                return Ok((tmp, f));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
            Err(e) => return Err(io_err(shown, e)),
        }
    }
}

/// Unregisters a temporary file (renamed into place or removed).
fn forget_temp(tmp: &Path) {
    pending().retain(|(t, _)| t != tmp);
}

/// Removes every registered temporary file; returns the destinations whose file it removed (a
/// file already renamed into place is not among them: that output was written whole).
fn remove_pending(list: &mut Vec<(PathBuf, PathBuf)>) -> Vec<PathBuf> {
    list.drain(..)
        .filter(|(tmp, _)| std::fs::remove_file(tmp).is_ok())
        .map(|(_, dest)| dest)
        .collect()
}

/// Ends the process for a Ctrl-C (exit 130, [`crate::progress::EXIT_INTERRUPTED`]): removes the
/// temporary files of the writes in progress and names their destinations (not written). Holds
/// the registry's lock until the end, so no write starts a new temporary file meanwhile.
pub(crate) fn exit_interrupted() -> ! {
    let mut list = pending();
    let lost = remove_pending(&mut list);
    if lost.is_empty() {
        eprint(format_args!("error: interrupted (Ctrl-C)\n"));
    }
    for dest in lost {
        eprint(format_args!(
            "error: interrupted (Ctrl-C) while writing {}: not written (its temporary file is removed)\n",
            dest.display()
        ));
    }
    std::process::exit(i32::from(crate::progress::EXIT_INTERRUPTED))
}

/// Prints `args` to stderr; a failing stderr is ignored (there is nowhere left to report it),
/// unlike `eprint!`, which panics.
pub fn eprint(args: std::fmt::Arguments<'_>) {
    let _ = io::stderr().write_fmt(args);
}

/// What the CLI does when writing to stdout fails with `e`; returns the exit code.
///
/// A closed pipe (`ftofc-design check specs | head -1`) means the reader has all it wants: the
/// command stops quietly with exit 0, as it would if it were killed by `SIGPIPE` in a shell that
/// ignores that. Any other error (a full disk) is reported on stderr with exit 2.
pub fn stdout_failure(e: &io::Error) -> u8 {
    if e.kind() == io::ErrorKind::BrokenPipe {
        0
    } else {
        eprint(format_args!("error: cannot write to stdout: {e}\n"));
        ftofc_design_core::error::EXIT_BAD_INPUT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the Ctrl-C exit does with the registry: a temporary file being written is removed
    /// and its destination named; one already renamed into place is not (it was written whole).
    #[test]
    fn pending_temporary_files_are_removed_and_named() {
        let dir = tempfile::tempdir().unwrap();
        let (dest_a, dest_b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
        let (tmp_a, _fa) = create_temp(dir.path(), "a.csv", &dest_a).unwrap();
        let (tmp_b, _fb) = create_temp(dir.path(), "b.csv", &dest_b).unwrap();
        assert!(tmp_a.exists() && tmp_b.exists());
        assert!(pending().iter().any(|(t, d)| t == &tmp_a && d == &dest_a));
        std::fs::rename(&tmp_b, &dest_b).unwrap();
        let mut list = vec![
            (tmp_a.clone(), dest_a.clone()),
            (tmp_b.clone(), dest_b.clone()),
        ];
        assert_eq!(remove_pending(&mut list), vec![dest_a]);
        assert!(list.is_empty() && !tmp_a.exists() && dest_b.exists());
        forget_temp(&tmp_a);
        forget_temp(&tmp_b);
        assert!(!pending().iter().any(|(t, _)| t == &tmp_a || t == &tmp_b));
    }

    /// A streamed write that fails leaves neither the destination nor a temporary file.
    #[test]
    fn a_failed_streamed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("x.csv");
        let err = write_atomic_with(&dest, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("formatter failed"))
        })
        .unwrap_err();
        assert!(err.to_string().contains("formatter failed"), "{err}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
