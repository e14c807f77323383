//! Finding the MJCF world scenes under `mjcf/`.
//!
//! A *world* is a complete scene that loads on its own. Object fragments are
//! not worlds: anything under a folder named `objects/` or `include/`, and any
//! file whose name starts with `_`, is skipped.

use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context, Result};

/// The shipped `mjcf/` tree, compiled into the binary so an installed
/// `spamplan` needs no checkout (`cargo install --path .`).
static SHIPPED: include_dir::Dir<'static> = include_dir::include_dir!("$CARGO_MANIFEST_DIR/mjcf");

/// Locates the `mjcf/` directory: `dir` itself if it exists; otherwise, for
/// the default relative `mjcf`, the shipped tree ([`shipped_mjcf`]), so the
/// binary works from any directory and after the checkout is gone.
pub fn mjcf_dir(dir: &Path) -> Result<PathBuf> {
    if dir.is_dir() {
        return Ok(dir.to_path_buf());
    }
    if dir == Path::new("mjcf") {
        return shipped_mjcf();
    }
    bail!("MJCF directory {} not found", dir.display())
}

/// The shipped MJCF tree on disk (MuJoCo reads files and their includes):
/// written once per content version under the system's temporary directory
/// as `spamplan-mjcf-HASH`, HASH the FNV-1a of every path and byte, so
/// binaries of different versions never share a tree. Written to a private
/// directory first and renamed into place, so a concurrent run never sees
/// half a tree.
pub fn shipped_mjcf() -> Result<PathBuf> {
    let mut files = Vec::new();
    collect(&SHIPPED, &mut files);
    files.sort_by_key(|f| f.path());
    let mut bytes = Vec::new();
    for f in &files {
        bytes.extend_from_slice(f.path().to_string_lossy().as_bytes());
        bytes.push(0);
        bytes.extend_from_slice(f.contents());
    }
    let hash = crate::seed::fnv1a(&bytes);
    let root = std::env::temp_dir().join(format!("spamplan-mjcf-{hash:016x}"));
    if root.is_dir() {
        return Ok(root);
    }
    let staging = std::env::temp_dir().join(format!(
        "spamplan-mjcf-{hash:016x}.{}.partial",
        std::process::id()
    ));
    let write = || -> std::io::Result<()> {
        for f in &files {
            let path = staging.join(f.path());
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)?;
            }
            std::fs::write(path, f.contents())?;
        }
        Ok(())
    };
    write()
        .with_context(|| format!("cannot unpack the shipped MJCF into {}", staging.display()))?;
    if std::fs::rename(&staging, &root).is_err() {
        // another run won the race; its tree is the same
        let _ = std::fs::remove_dir_all(&staging);
    }
    ensure!(
        root.is_dir(),
        "cannot unpack the shipped MJCF into {}",
        root.display()
    );
    Ok(root)
}

fn collect<'a>(dir: &'a include_dir::Dir<'a>, out: &mut Vec<&'a include_dir::File<'a>>) {
    out.extend(dir.files());
    for d in dir.dirs() {
        collect(d, out);
    }
}

/// All world scenes under `root`, sorted by path.
pub fn world_scenes(root: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    walk(root, &mut out)?;
    out.sort();
    Ok(out)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let entries = std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))?;
    for entry in entries {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_dir() {
            if name != "objects" && name != "include" {
                walk(&path, out)?;
            }
        } else if name.ends_with(".xml") && !name.starts_with('_') {
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("reading {}", path.display()))?;
            if text.contains("<worldbody") {
                out.push(path);
            }
        }
    }
    Ok(())
}

/// Scene name used in result rows: the path below `root` without `.xml`.
pub fn scene_name(root: &Path, path: &Path) -> String {
    path.strip_prefix(root)
        .unwrap_or(path)
        .with_extension("")
        .to_string_lossy()
        .replace('\\', "/")
}

/// `mjcf/grasp/robot.xml` of the crate (absolute).
pub fn default_robot_scene() -> Result<PathBuf> {
    Ok(mjcf_dir("mjcf".as_ref())?.join("grasp/robot.xml"))
}

/// `mjcf/grasp/table.xml` of the crate (absolute): the table alone.
pub fn default_table_scene() -> Result<PathBuf> {
    Ok(mjcf_dir("mjcf".as_ref())?.join("grasp/table.xml"))
}

/// `mjcf/objects/` of the crate.
pub fn default_objects_dir() -> Result<PathBuf> {
    Ok(mjcf_dir("mjcf".as_ref())?.join("objects"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fragments_are_not_worlds() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        std::fs::create_dir_all(root.join("objects")).unwrap();
        std::fs::create_dir_all(root.join("push")).unwrap();
        let world = "<mujoco><worldbody/></mujoco>";
        std::fs::write(root.join("push/a.xml"), world).unwrap();
        std::fs::write(root.join("push/_part.xml"), world).unwrap();
        std::fs::write(root.join("objects/jug.xml"), world).unwrap();
        std::fs::write(root.join("push/notes.txt"), world).unwrap();
        std::fs::write(root.join("defaults.xml"), "<mujoco><default/></mujoco>").unwrap();
        let found = world_scenes(root).unwrap();
        assert_eq!(found, vec![root.join("push/a.xml")]);
        assert_eq!(scene_name(root, &found[0]), "push/a");
    }
}
