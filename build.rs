//! Bakes the MuJoCo library directory into the binaries' rpath so `vfm` and the tests run without
//! LD_LIBRARY_PATH (cargo drops search paths outside target/ at run time).
fn main() {
    let manifest_dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let lib_dir = std::path::Path::new(&manifest_dir).join(".mujoco/lib");
    if !lib_dir.join("libmujoco.so").exists() {
        panic!("MuJoCo 3.17.0 is missing from {}: run scripts/setup.sh first", lib_dir.display());
    }
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    println!("cargo::rerun-if-changed=build.rs");
}
