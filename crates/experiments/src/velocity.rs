//! The thesis' velocity estimator (§5.3.1): second-order backward differences of the tracked
//! position.

/// BDF2 velocity at each sample from the third on: v_k = (3 p_k − 4 p_{k−1} + p_{k−2}) / (2 Δt).
/// `samples` are (t, [x, y]) at a constant rate; gaps (not tracked) restart the estimator.
pub fn backward_difference_velocities(samples: &[(f64, Option<[f64; 2]>)]) -> Vec<(f64, [f64; 2])> {
    let mut out = Vec::new();
    for w in samples.windows(3) {
        let (Some(p0), Some(p1), Some(p2)) = (w[0].1, w[1].1, w[2].1) else {
            continue;
        };
        let dt = 0.5 * (w[2].0 - w[0].0);
        if dt <= 0.0 {
            continue;
        }
        let v = [
            (3.0 * p2[0] - 4.0 * p1[0] + p0[0]) / (2.0 * dt),
            (3.0 * p2[1] - 4.0 * p1[1] + p0[1]) / (2.0 * dt),
        ];
        out.push((w[2].0, v));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_a_parabola_and_restarts_after_a_gap() {
        // p(t) = (2t + t², -t): BDF2 is exact for quadratics, v = (2 + 2t, -1)
        let dt = 1.0 / 30.0;
        let mut samples: Vec<(f64, Option<[f64; 2]>)> = (0..10)
            .map(|k| {
                let t = k as f64 * dt;
                (t, Some([2.0 * t + t * t, -t]))
            })
            .collect();
        let v = backward_difference_velocities(&samples);
        assert_eq!(v.len(), 8);
        for (t, v) in &v {
            assert!((v[0] - (2.0 + 2.0 * t)).abs() < 1e-9 && (v[1] + 1.0).abs() < 1e-9);
        }
        samples[5].1 = None;
        assert_eq!(
            backward_difference_velocities(&samples).len(),
            5,
            "no estimate spans a lost frame"
        );
    }
}
