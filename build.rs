//! Bakes the MuJoCo library directory into the binaries' rpath so `vfm` and the tests run without
//! LD_LIBRARY_PATH (cargo drops search paths outside target/ at run time).
//! The directory is `MUJOCO_DYNAMIC_LINK_DIR` (set to this checkout's `.mujoco/lib` by .cargo/config.toml);
//! watching that variable makes a second checkout that shares the cargo target dir re-bake its own path.
fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let lib_dir = match std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        Ok(dir) => std::path::PathBuf::from(dir),
        Err(_) => {
            let manifest_dir =
                std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
            std::path::Path::new(&manifest_dir).join(".mujoco/lib")
        }
    };
    if !lib_dir.join("libmujoco.so").exists() {
        panic!(
            "MuJoCo 3.17.0 is missing from {}: run scripts/setup.sh first",
            lib_dir.display()
        );
    }
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    // The commit the binary was built from, for the records it writes (`vfm bench`).
    let manifest_dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(&manifest_dir)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    println!(
        "cargo::rustc-env=VFM_BUILD_COMMIT={commit}{}",
        if dirty { "-dirty" } else { "" }
    );
    for watched in [".git/HEAD", ".git/refs/heads", ".git/index"] {
        let path = std::path::Path::new(&manifest_dir).join(watched);
        if path.exists() {
            println!("cargo::rerun-if-changed={}", path.display());
        }
    }
}
