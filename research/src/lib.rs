//! Research probes, one per file in `examples/`: the measurements behind the twin's model choices
//! (reduced model against MuJoCo, contact and rotation probes, the detector's settings). They read
//! their settings from `VFM_*` environment variables (see each file's header) and are never built
//! by the product's `cargo test`: run one with `cargo run --release -p vfm-research --example
//! NAME`.

/// The pad contact a probe runs: `VFM_PAD_CONTACT=exact`, else MuJoCo's own.
pub fn pad_contact_from_env() -> vfm_twin::PadContact {
    match std::env::var("VFM_PAD_CONTACT").as_deref() {
        Ok("exact") => vfm_twin::PadContact::Exact,
        _ => vfm_twin::PadContact::Mujoco,
    }
}
