//! Drift speed against object mass on the reduced model, for a grid of bending-plate stiffness, ERM
//! strength and grip: where the thesis' Table 5.3 (ID card 3.77 g fastest, ruler 10.43 g slow)
//! could come from. `cargo run --release -p vfm-research --example mass_sweep -- K_N_M ERM_KG
//! GRIP_N MU`
use vfm_core::Spin;
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{ModelSource, ObjectKind};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let [k, erm, grip, mu] = [args[0], args[1], args[2], args[3]];
    let mut line = format!(
        "k {k:>6} erm {:.2} g grip {grip:.2} mu {mu:.2} |",
        erm * 1e3
    );
    for mass_g in [0.7, 1.0, 2.0, 3.77, 4.68, 7.0, 10.43, 14.84] {
        let mut p =
            ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::UtilityKnife).unwrap();
        p.plate_stiffness_n_m = k;
        p.plate_damping_n_s_m = 0.06 * (k * p.pad_mass_kg).sqrt();
        p.erm_mass_kg = erm;
        p.object_mass_kg = mass_g * 1e-3;
        p.friction = mu;
        let mut m = ReducedModel::new(p, grip, 0.0);
        m.place([0.0, 0.0], 0.0);
        m.set_erm(200.0, Spin::Ccw);
        m.step_n(m.steps_for(0.15));
        let x0 = m.object_pose().x_m;
        m.step_n(m.steps_for(0.25));
        let v = (m.object_pose().x_m - x0) / 0.25 * 1e3;
        line += &format!(" {v:7.2}");
    }
    println!("{line}");
}
