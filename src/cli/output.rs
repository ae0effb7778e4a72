//! Where a command's text goes: stdout (returned whole, printed only when the command
//! succeeded) or `--output FILE` (streamed into a temporary file beside it, renamed when
//! the command succeeded, removed when it failed). Either way a failed command leaves
//! nothing behind.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::{CliError, Result};

/// Text output of one command.
pub struct TextOut {
    target: Target,
}

enum Target {
    Stdout(String),
    File {
        path: PathBuf,
        tmp: PathBuf,
        writer: Option<BufWriter<File>>,
    },
}

fn write_error(path: &Path, source: std::io::Error) -> CliError {
    CliError::Write {
        path: path.to_path_buf(),
        source,
    }
}

impl TextOut {
    /// To `output`, or to stdout when `None`.
    pub fn new(output: Option<&Path>) -> Result<Self> {
        let target = match output {
            None => Target::Stdout(String::new()),
            Some(path) => {
                let tmp = partial(path);
                let f = File::create(&tmp).map_err(|e| write_error(path, e))?;
                Target::File {
                    path: path.to_path_buf(),
                    tmp,
                    writer: Some(BufWriter::new(f)),
                }
            }
        };
        Ok(TextOut { target })
    }

    /// Whether the text goes to stdout (and is held in memory until the end).
    pub fn is_stdout(&self) -> bool {
        matches!(self.target, Target::Stdout(_))
    }

    /// Appends `s`.
    pub fn push(&mut self, s: &str) -> Result<()> {
        match &mut self.target {
            Target::Stdout(buf) => buf.push_str(s),
            Target::File { path, writer, .. } => {
                if let Some(w) = writer {
                    w.write_all(s.as_bytes())
                        .map_err(|e| write_error(path, e))?;
                }
            }
        }
        Ok(())
    }

    /// Completes the output: the text for stdout, or an empty string once the file is
    /// in place.
    pub fn finish(mut self) -> Result<String> {
        match &mut self.target {
            Target::Stdout(buf) => Ok(std::mem::take(buf)),
            Target::File { path, tmp, writer } => {
                if let Some(w) = writer.take() {
                    let f = w
                        .into_inner()
                        .map_err(|e| write_error(path, e.into_error()))?;
                    f.sync_all().map_err(|e| write_error(path, e))?;
                }
                std::fs::rename(&*tmp, &*path).map_err(|e| write_error(path, e))?;
                Ok(String::new())
            }
        }
    }
}

impl Drop for TextOut {
    fn drop(&mut self) {
        if let Target::File { tmp, writer, .. } = &mut self.target {
            // still open: the command failed before finish(); leave nothing behind
            if writer.take().is_some() {
                let _ = std::fs::remove_file(&*tmp);
            }
        }
    }
}

/// Writes rendered files (figures and their CSVs) after everything was computed: each
/// into a temporary file beside it first, then all renamed into place, so that a file
/// that cannot be written (a missing directory) leaves none of them behind.
pub fn write_files(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    let mut staged: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    let unstage = |staged: &[(PathBuf, &Path)]| {
        for (tmp, _) in staged {
            let _ = std::fs::remove_file(tmp);
        }
    };
    for (p, bytes) in files {
        let tmp = partial(p);
        if let Err(e) = std::fs::write(&tmp, bytes) {
            unstage(&staged);
            let _ = std::fs::remove_file(&tmp);
            return Err(write_error(p, e));
        }
        staged.push((tmp, p));
    }
    for (i, (tmp, p)) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, p) {
            unstage(&staged[i..]);
            return Err(write_error(p, e));
        }
    }
    Ok(())
}

/// The temporary name a file is written under before it is renamed into place.
fn partial(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".partial-{}", std::process::id()));
    path.with_file_name(name)
}

/// `p` with its directory resolved on disk where it exists (`./a.csv` and `a.csv` are one).
fn resolve(p: &Path) -> PathBuf {
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
    dir.join(p.file_name().unwrap_or_default())
}

/// Whether two output paths name one file ([`distinct_outputs`]' comparison).
pub fn same_file(a: &Path, b: &Path) -> bool {
    resolve(a) == resolve(b)
}

/// Refuses `--output` when it names one of the files a command writes beside it.
pub fn output_apart(output: Option<&Path>, files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    match output.and_then(|o| files.iter().find(|(p, _)| same_file(o, p)).map(|f| (o, f))) {
        Some((o, (p, _))) => Err(CliError::flag(
            "--output",
            format!(
                "{} is {}, a file of --plot; give each output its own file",
                o.display(),
                p.display()
            ),
        )),
        None => Ok(()),
    }
}

/// Refuses two of a command's output files that are one file (`out.csv` and
/// `./out.csv`, or a name given to two flags): the second would overwrite the first.
/// Compared by their directory resolved on disk (where it exists) and their name.
pub fn distinct_outputs(outputs: &[(&'static str, &Path)]) -> Result<()> {
    let resolved: Vec<PathBuf> = outputs.iter().map(|(_, p)| resolve(p)).collect();
    for (i, (flag, path)) in outputs.iter().enumerate() {
        if let Some(j) = resolved[..i].iter().position(|r| *r == resolved[i]) {
            return Err(CliError::flag(
                flag,
                format!(
                    "{} is the same file as {} of {}; give each output its own file",
                    path.display(),
                    outputs[j].1.display(),
                    outputs[j].0
                ),
            ));
        }
    }
    Ok(())
}

/// `files` and a command's `text` together: the text to `--output` in the same
/// [`write_files`] (so a file that cannot be written leaves none of the others), or
/// back for stdout once `files` are in place.
pub fn deliver_with(
    text: String,
    output: Option<&Path>,
    mut files: Vec<(PathBuf, Vec<u8>)>,
) -> Result<String> {
    match output {
        Some(o) => {
            files.push((o.to_path_buf(), text.into_bytes()));
            write_files(&files)?;
            Ok(String::new())
        }
        None => {
            write_files(&files)?;
            Ok(text)
        }
    }
}
