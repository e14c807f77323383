//! Generates Rust bindings for Debian's MuJoCo 2.2.2 (`libmujoco-dev`) and links `libmujoco`.
//!
//! Overrides: `MUJOCO_INCLUDE` (directory holding `mujoco/mujoco.h`, or `mujoco.h` itself)
//! and `MUJOCO_LIB` (directory holding `libmujoco.so`).

use std::env;
use std::path::PathBuf;

const INSTALL_HINT: &str =
    "install Debian's packages with: apt-get install -y libmujoco-dev libclang-dev";

fn main() {
    println!("cargo:rerun-if-env-changed=MUJOCO_INCLUDE");
    println!("cargo:rerun-if-env-changed=MUJOCO_LIB");
    println!("cargo:rerun-if-changed=build.rs");
    // the shipped scenes are compiled in (src/world/scenes.rs)
    println!("cargo:rerun-if-changed=mjcf");
    bake_git_commit();

    let include_root = env::var_os("MUJOCO_INCLUDE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/include"));
    let header = [
        include_root.join("mujoco/mujoco.h"),
        include_root.join("mujoco.h"),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .unwrap_or_else(|| {
        fail(&format!(
            "MuJoCo header not found under {} (looked for mujoco/mujoco.h and mujoco.h); {INSTALL_HINT}, \
             or point MUJOCO_INCLUDE at the directory holding mujoco/mujoco.h",
            include_root.display()
        ))
    });
    let header_dir = header.parent().expect("header has a parent").to_path_buf();
    println!("cargo:rerun-if-changed={}", header.display());

    if let Some(lib) = env::var_os("MUJOCO_LIB") {
        println!(
            "cargo:rustc-link-search=native={}",
            PathBuf::from(lib).display()
        );
    }
    println!("cargo:rustc-link-lib=dylib=mujoco");

    // Catch a missing libclang here, where we can name the package, instead of
    // letting bindgen panic with its own message.
    let bindings = std::panic::catch_unwind(|| {
        bindgen::Builder::default()
            .header(header.to_string_lossy())
            .clang_arg(format!("-I{}", header_dir.display()))
            .clang_arg(format!(
                "-I{}",
                header_dir.parent().unwrap_or(&header_dir).display()
            ))
            .allowlist_function("mj_.*|mju_.*")
            .allowlist_type("mj.*")
            .allowlist_var("mj.*")
            // The error/warning hooks are declared by hand in src/mujoco/ffi.rs with the
            // "C-unwind" ABI that our handler needs.
            .blocklist_item("mju_user_error|mju_user_warning|mju_user_malloc|mju_user_free")
            .blocklist_item("mjcb_.*")
            // mju_error unwinds (our handler resumes a Rust unwind), so every imported
            // function must be allowed to unwind.
            .override_abi(bindgen::Abi::CUnwind, ".*")
            .default_enum_style(bindgen::EnumVariation::ModuleConsts)
            .layout_tests(false)
            .derive_default(true)
            .generate_comments(false)
            .generate()
    });
    let bindings = match bindings {
        Ok(Ok(b)) => b,
        Ok(Err(e)) => fail(&format!(
            "bindgen failed on {}: {e}; {INSTALL_HINT}",
            header.display()
        )),
        Err(_) => fail(&format!(
            "bindgen could not run (is libclang installed?); {INSTALL_HINT}"
        )),
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR set by cargo"));
    bindings
        .write_to_file(out.join("mujoco_bindings.rs"))
        .unwrap_or_else(|e| fail(&format!("cannot write bindings: {e}")));
}

fn fail(msg: &str) -> ! {
    eprintln!("error: spamplan build: {msg}");
    println!("cargo:warning=spamplan build: {msg}");
    std::process::exit(1);
}

/// `SPAMPLAN_GIT_COMMIT`: the commit the binary is built from ("unknown"
/// outside a git checkout), recorded in every results meta. Rebuilt when HEAD
/// moves: the files git keeps HEAD and its branch in are found by asking git
/// (`.git` is a file in a worktree, and a branch lives in `refs/heads/…` or
/// in `packed-refs`), and each one that exists is watched.
fn bake_git_commit() {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .filter(|s| !s.is_empty())
    };
    let dirs = git(&["rev-parse", "--git-dir"]).zip(git(&["rev-parse", "--git-common-dir"]));
    if let Some((own, common)) = dirs {
        let (own, common) = (
            std::path::PathBuf::from(own),
            std::path::PathBuf::from(common),
        );
        let mut watched = vec![own.join("HEAD"), common.join("packed-refs")];
        if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
            watched.push(common.join(branch));
        }
        for f in watched.iter().filter(|f| f.exists()) {
            println!("cargo:rerun-if-changed={}", f.display());
        }
    }
    // a binary built from uncommitted changes says so for as long as it
    // lives, even once they are committed: the sources are watched, so the
    // commit is baked again whenever they change
    for watched in ["src", "Cargo.toml", "Cargo.lock"] {
        println!("cargo:rerun-if-changed={watched}");
    }
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = commit != "unknown"
        && git(&[
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            "src",
            "Cargo.toml",
            "Cargo.lock",
            "build.rs",
            "mjcf",
        ])
        .is_some();
    let suffix = if dirty { "-dirty" } else { "" };
    println!("cargo:rustc-env=SPAMPLAN_GIT_COMMIT={commit}{suffix}");
}
