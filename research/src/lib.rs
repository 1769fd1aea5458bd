//! Research probes, one per file in `examples/`: the measurements behind the twin's model choices
//! (reduced model against MuJoCo, contact and rotation probes, the detector's settings). They read
//! their settings from `VFM_*` environment variables (see each file's header) and are never built
//! by the product's `cargo test`: run one with `cargo run --release -p vfm-research --example
//! NAME`.
