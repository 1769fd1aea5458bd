use vfm::experiment::mechanism::uphill_velocity_mm_s;
use vfm::rig::{ReducedRig, RunSettings, SafeRig};
use vfm::twin::reduced::{ReducedModel, ReducedParams};
use vfm::twin::{ModelSource, ObjectKind};
fn main() {
    let base = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk).unwrap();
    let grips = [0.03, 0.05, 0.08, 0.12, 0.17, 0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0];
    for erm_g in [0.22, 0.24, 0.26, 0.28] {
        for angle in [25.0, 30.0, 50.0, 60.0, 65.0] {
            let mut line = format!("erm {erm_g} g {angle}°:");
            for &g in &grips {
                let mut p = base;
                let scale = erm_g * 1e-3 / p.erm_mass_kg;
                p.pad_mass_kg += p.erm_mass_kg * (scale - 1.0);
                p.erm_mass_kg *= scale;
                let model = ReducedModel::new(p, g, angle);
                let gv = model.gravity_o;
                let down = [gv[0] / gv[0].hypot(gv[1]), gv[1] / gv[0].hypot(gv[1])];
                let mut rig = SafeRig::new(ReducedRig::new(model, 30.0, [0.0, 0.0]));
                let v = uphill_velocity_mm_s(&mut rig, down, 0.5, &RunSettings::default()).ok().flatten();
                line += &format!(" {:>6}", v.map(|v| format!("{v:.1}")).unwrap_or("out".into()));
            }
            println!("{line}");
        }
    }
}
