//! A results directory's identity: everything that decides its rows (seed,
//! perturbation, caps, parameters, the content of every object and scene
//! file), recorded in each suite's meta file under `"identity"`.
//!
//! `--resume` appends to a directory only when the request has the same
//! identity, and `merge` joins only directories of one identity: a
//! difference is one error naming the field and both values. The commit is
//! information, not identity (a refactor keeps rows identical).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context as _, Result};
use serde_json::{Map, Value};

/// Identity fields of object files given by path: `object:NAME`.
pub const OBJECT_PREFIX: &str = "object:";

/// FNV-1a (64 bit) of `bytes`, as 16 hex digits.
pub fn content_hash(bytes: &[u8]) -> String {
    format!("{:016x}", crate::seed::fnv1a(bytes))
}

/// [`content_hash`] of a file's content.
pub fn file_hash(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    Ok(content_hash(&bytes))
}

/// [`content_hash`] over every file under `dir` (sorted by path; each
/// file's relative path and content).
pub fn tree_hash(dir: &Path) -> Result<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
        let entries =
            std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?;
        for e in entries {
            let p = e?.path();
            if p.is_dir() {
                walk(&p, out)?;
            } else {
                out.push(p);
            }
        }
        Ok(())
    }
    let mut files = Vec::new();
    walk(dir, &mut files)?;
    files.sort();
    let mut all = Vec::new();
    for f in files {
        all.extend(f.strip_prefix(dir).unwrap_or(&f).to_string_lossy().bytes());
        all.push(0);
        all.extend(std::fs::read(&f).with_context(|| format!("cannot read {}", f.display()))?);
        all.push(0);
    }
    Ok(content_hash(&all))
}

/// The `"identity"` object of a suite's meta JSON in `dir`, if the file and the field exist.
pub fn recorded(dir: &Path, meta_file: &str) -> Result<Option<Map<String, Value>>> {
    let p = dir.join(meta_file);
    let Ok(text) = std::fs::read_to_string(&p) else {
        return Ok(None);
    };
    let v: Value =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", p.display()))?;
    Ok(v.get("identity").and_then(|i| i.as_object()).cloned())
}

/// The first field (sorted) whose value differs between `a` and `b`, with both values.
fn difference(a: &Map<String, Value>, b: &Map<String, Value>) -> Option<(String, String, String)> {
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter().find_map(|k| {
        let (x, y) = (a.get(k), b.get(k));
        // an object file one side does not use is a wider request, not a difference
        let widened = k.starts_with(OBJECT_PREFIX) && (x.is_none() || y.is_none());
        (x != y && !widened).then(|| {
            let show = |v: Option<&Value>| v.map_or("(absent)".to_string(), |v| v.to_string());
            (k.clone(), show(x), show(y))
        })
    })
}

/// `--resume` into `dir`: the rows there must come from a run of the same identity.
pub fn check_resume(dir: &Path, meta_file: &str, request: &Map<String, Value>) -> Result<()> {
    let Some(old) = recorded(dir, meta_file)? else {
        if dir.join(meta_file).exists() {
            bail!(
                "--resume: {} records no run identity (written by an older spamplan); use another --out, or run without --resume to discard its rows",
                dir.join(meta_file).display()
            );
        }
        return Ok(());
    };
    if let Some((field, was, now)) = difference(&old, request) {
        bail!(
            "--resume: {} holds rows of a run with {field} = {was}, this run has {field} = {now}; use another --out, or run without --resume to discard them",
            dir.display()
        );
    }
    Ok(())
}

/// `merge`: every directory holding `meta_file` must have the same identity.
pub fn check_merge(dirs: &[PathBuf], meta_file: &str) -> Result<()> {
    let mut first: Option<(&PathBuf, Map<String, Value>)> = None;
    for d in dirs {
        if !d.join(meta_file).exists() {
            continue;
        }
        let Some(id) = recorded(d, meta_file)? else {
            bail!(
                "merge: {} records no run identity; only directories written by one run (its shards) can be merged",
                d.join(meta_file).display()
            );
        };
        match &first {
            None => first = Some((d, id)),
            Some((d0, id0)) => {
                if let Some((field, a, b)) = difference(id0, &id) {
                    bail!(
                        "merge: {} has {field} = {a} but {} has {field} = {b}; only shards of one run can be merged",
                        d0.display(),
                        d.display()
                    );
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn map(v: Value) -> Map<String, Value> {
        v.as_object().unwrap().clone()
    }

    #[test]
    fn the_first_differing_field_is_named_with_both_values() {
        let a = map(json!({"seed": 1, "perturb": 0.0}));
        let b = map(json!({"seed": 2, "perturb": 0.0}));
        assert_eq!(
            difference(&a, &b),
            Some(("seed".into(), "1".into(), "2".into()))
        );
        assert_eq!(difference(&a, &a), None);
        let c = map(json!({"seed": 1}));
        assert_eq!(
            difference(&a, &c),
            Some(("perturb".into(), "0.0".into(), "(absent)".into()))
        );
    }

    #[test]
    fn content_hashes_differ_with_content() {
        assert_ne!(content_hash(b"mass=\"1\""), content_hash(b"mass=\"2\""));
        assert_eq!(content_hash(b"x"), content_hash(b"x"));
    }
}
