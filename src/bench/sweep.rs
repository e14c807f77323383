//! What makes a long sweep safe to run: every finished trial is appended and
//! flushed at once, `--resume` continues from the CSVs already on disk without
//! repeating or duplicating a trial, `--shard i/n` runs a deterministic 1/n of
//! the trials, and `merge` puts shards back together.

use std::fs::{File, OpenOptions};
use std::path::Path;

use anyhow::{bail, Context as _, Result};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// `--shard i/n`: this process runs the jobs whose index ≡ i (mod n), 0 ≤ i < n
/// (0-based, like a SLURM array `--array=0-(n-1)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    pub fn takes(&self, job: usize) -> bool {
        job % self.count == self.index
    }
}

/// Reads every complete row of a CSV. The writers end every row with a
/// newline, so a last line without one was cut short by an interrupted run:
/// it is dropped, and the file truncated after the last complete row so
/// appends stay valid. Any other row that does not parse is an error (a file
/// from another version must not be silently emptied by `--resume`).
pub fn read_rows<T: DeserializeOwned + Serialize>(path: &Path) -> Result<Vec<T>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let complete = match text.iter().rposition(|&b| b == b'\n') {
        Some(i) => i + 1,
        None => 0,
    };
    let mut r = csv::Reader::from_reader(&text[..complete]);
    let mut rows = Vec::new();
    for (i, rec) in r.deserialize::<T>().enumerate() {
        rows.push(rec.with_context(|| {
            format!(
                "row {} of {} does not parse (written by another version? move the file away)",
                i + 1,
                path.display()
            )
        })?);
    }
    if complete < text.len() {
        OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|f| f.set_len(complete as u64))
            .with_context(|| format!("cannot repair {}", path.display()))?;
    }
    Ok(rows)
}

/// A CSV that gets one flushed row at a time; opened for appending when it
/// already has rows (no second header).
pub struct Appender(csv::Writer<File>);

impl Appender {
    /// A fresh file (truncating any old one).
    pub fn create(path: &Path) -> Result<Appender> {
        Ok(Appender(csv::Writer::from_path(path).with_context(
            || format!("cannot write {}", path.display()),
        )?))
    }

    /// Appends to `path`, writing the header only if the file is new or empty.
    pub fn append(path: &Path) -> Result<Appender> {
        let has_rows = std::fs::metadata(path)
            .map(|m| m.len() > 0)
            .unwrap_or(false);
        let f = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .with_context(|| format!("cannot append to {}", path.display()))?;
        Ok(Appender(
            csv::WriterBuilder::new()
                .has_headers(!has_rows)
                .from_writer(f),
        ))
    }

    /// Writes and flushes one row, never cut by Ctrl-C ([`super::interrupt`]).
    pub fn push<T: Serialize>(&mut self, row: &T) -> Result<()> {
        let _whole = super::interrupt::row_guard();
        self.0.serialize(row)?;
        self.0.flush()?;
        Ok(())
    }
}

/// The rows of a suite's two CSVs (`runs`, `detail`) over every shard
/// directory that has `runs`, concatenated in directory order; None if no
/// directory has it (for `merge`).
pub fn read_shards<R, D>(
    dirs: &[std::path::PathBuf],
    runs: &str,
    detail: &str,
) -> Result<Option<(Vec<R>, Vec<D>)>>
where
    R: DeserializeOwned + Serialize,
    D: DeserializeOwned + Serialize,
{
    let mut out: Option<(Vec<R>, Vec<D>)> = None;
    for d in dirs.iter().filter(|d| d.join(runs).exists()) {
        let (r, x) = out.get_or_insert_with(|| (Vec::new(), Vec::new()));
        r.extend(read_rows::<R>(&d.join(runs))?);
        x.extend(read_rows::<D>(&d.join(detail))?);
    }
    Ok(out)
}

/// Checks that merge inputs exist before anything is written.
pub fn check_dirs(dirs: &[std::path::PathBuf]) -> Result<()> {
    if dirs.is_empty() {
        bail!("merge needs at least one results directory");
    }
    for d in dirs {
        if !d.is_dir() {
            bail!("results directory {} not found", d.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_jobs() {
        let shards: Vec<Shard> = (0..3).map(|index| Shard { index, count: 3 }).collect();
        for job in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.takes(job)).count(), 1);
        }
    }

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Row {
        a: u32,
        b: String,
    }

    #[test]
    fn a_cut_last_line_is_dropped_and_appends_continue() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        std::fs::write(&p, "a,b\n1,one\n2,two\n3,thr").unwrap();
        let rows: Vec<Row> = read_rows(&p).unwrap();
        assert_eq!(rows.len(), 2);
        let mut w = Appender::append(&p).unwrap();
        w.push(&Row {
            a: 3,
            b: "three".into(),
        })
        .unwrap();
        drop(w);
        let rows: Vec<Row> = read_rows(&p).unwrap();
        assert_eq!(rows.iter().map(|r| r.a).collect::<Vec<_>>(), vec![1, 2, 3]);
        assert_eq!(rows[2].b, "three", "the cut 'thr' row is gone");
    }

    #[test]
    fn a_foreign_file_is_an_error_not_emptied() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        std::fs::write(&p, "a,c\n1,one\n").unwrap();
        assert!(read_rows::<Row>(&p).is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a,c\n1,one\n");
    }
}
