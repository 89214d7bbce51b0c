//! The fingertip experiment: the crank radius R and the pivot height y_C of
//! the linkage (Appendix 1, Eq. A7), from the fingertip's travel against the
//! slider's.
//!
//! Why: F_e is the slider's unbalanced force carried to the fingertips by the
//! linkage, F_e = r / (2 ∂x/∂θ) (Eq. 34) with θ(y) from A7, so the
//! transmission dx_f/dy sets the force's scale. A few tenths of a millimetre
//! of manufacturing error in R or in the pivot's position change that ratio
//! by about a percent, which is a held-grasp bias of several hundredths of a
//! newton per newton of grip, as large as the piston area's error. Nothing
//! else on the rig sees the geometry: the pressure experiments only see y.
//!
//! The experiment rides along with the displacement experiment: while the
//! stage steps the sealed slider through the stroke, a dial indicator (or
//! a laser distance sensor) on the fingertip reads its position along x.
//! The indicator's zero is arbitrary, so the model is
//!
//! x_meas = x_f(y; R, y_C) + c,
//!
//! x_f from A7 (θ from y, then x_f = l sin(θ − θ0) + x_tip), with R, y_C
//! and c fitted by damped Gauss–Newton. L, l and θ0 keep their drawing
//! values: over a ±8 mm stroke their effects on x_f(y) are nearly the same
//! curves as those of R and y_C (the normal matrix would be near-singular),
//! and what the force needs, the curve's slope, is fitted either way.
use estimator::calibration::FitQuality;
use estimator::kinematics::Linkage;
use nalgebra::{Matrix3, Vector3};

/// The fitted geometry may differ from the drawing by at most this
/// fraction; more is a wrong file or a different gripper, not a tolerance.
pub const MAX_CHANGE: f64 = 0.2;
/// Fewest samples; three parameters need more than three.
pub const MIN_POINTS: usize = 6;
/// Smallest span of y, m: a shorter stroke does not show the curve.
pub const MIN_SPAN: f64 = 4e-3;

/// Result of [`fit`].
#[derive(Clone, Debug)]
#[allow(non_snake_case)]
pub struct KinematicsFit {
    /// Crank radius |CB|, m, and its standard error.
    pub R: f64,
    pub R_se: f64,
    /// Height of the crank pivot C, m, and its standard error.
    pub y_C: f64,
    pub y_C_se: f64,
    /// The indicator's zero: x_meas − x_f, m.
    pub offset: f64,
    /// Predicted against measured x, rms residual in m.
    pub quality: FitQuality<f64>,
}

fn with(base: &Linkage<f64>, p: &Vector3<f64>) -> Linkage<f64> {
    Linkage { R: p[0], y_C: p[1], ..*base }
}

/// x_f + c at every sample, or the index of the first y the linkage cannot
/// reach with these parameters.
fn predict(base: &Linkage<f64>, p: &Vector3<f64>, samples: &[(f64, f64)]) -> Result<Vec<f64>, usize> {
    let l = with(base, p);
    let fixed = l.fixed_angles();
    samples
        .iter()
        .enumerate()
        .map(|(i, &(y, _))| l.point_of_y(&fixed, y).map(|pt| pt.x_f(&l) + p[2]).ok_or(i))
        .collect()
}

fn cost(pred: &[f64], samples: &[(f64, f64)]) -> f64 {
    pred.iter().zip(samples).map(|(x, s)| (s.1 - x).powi(2)).sum()
}

/// Fits R, y_C and the indicator's zero to `samples` of (y, x_meas), both m;
/// the other dimensions come from `base`. `Err` says what is wrong, naming
/// the sample index (`index i`) where one is to blame.
#[allow(non_snake_case)]
pub fn fit(samples: &[(f64, f64)], base: &Linkage<f64>) -> Result<KinematicsFit, String> {
    if samples.len() < MIN_POINTS {
        return Err(format!("too few points: {} (need at least {MIN_POINTS})", samples.len()));
    }
    if let Some(i) = samples.iter().position(|s| !(s.0.is_finite() && s.1.is_finite())) {
        return Err(format!("index {i}: y = {} m, x_f = {} m is not a number", samples[i].0, samples[i].1));
    }
    let (lo, hi) = samples.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| (a.min(s.0), b.max(s.0)));
    if hi - lo < MIN_SPAN {
        return Err(format!(
            "y spans only {:.2} mm (need at least {:.0} mm of stroke to see the linkage's curve)",
            (hi - lo) * 1e3,
            MIN_SPAN * 1e3
        ));
    }
    let reach = |i: usize| {
        format!(
            "index {i}: y = {:.3} mm is beyond the reach of the linkage (R = {:.3} mm, y_C = {:.3} mm); is y the slider's travel from rest?",
            samples[i].0 * 1e3,
            base.R * 1e3,
            base.y_C * 1e3
        )
    };
    let mut p = Vector3::new(base.R, base.y_C, 0.0);
    let first = predict(base, &p, samples).map_err(reach)?;
    p[2] = samples.iter().zip(&first).map(|(s, x)| s.1 - x).sum::<f64>() / samples.len() as f64;
    let mut pred = predict(base, &p, samples).map_err(reach)?;
    let mut c0 = cost(&pred, samples);
    // Levenberg–Marquardt damping of the Gauss–Newton step: the model is
    // smooth and starts close (the drawing), so the damping rarely acts; it
    // keeps a step from leaving the linkage's reach.
    let mut lambda = 1e-3;
    let h = 1e-7; // m: central differences, truncation ~h² against mm-scale curvature
    let mut jtj = Matrix3::zeros();
    for _ in 0..100 {
        let mut jac = Vec::with_capacity(samples.len());
        for k in 0..2 {
            let mut up = p;
            let mut dn = p;
            up[k] += h;
            dn[k] -= h;
            let a = predict(base, &up, samples).map_err(reach)?;
            let b = predict(base, &dn, samples).map_err(reach)?;
            jac.push(a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect::<Vec<_>>());
        }
        jtj = Matrix3::zeros();
        let mut jtr = Vector3::zeros();
        for i in 0..samples.len() {
            let row = Vector3::new(jac[0][i], jac[1][i], 1.0);
            jtj += row * row.transpose();
            jtr += row * (samples[i].1 - pred[i]);
        }
        let mut improved = false;
        for _ in 0..20 {
            let mut damped = jtj;
            for k in 0..3 {
                damped[(k, k)] *= 1.0 + lambda;
            }
            let Some(step) = damped.lu().solve(&jtr) else {
                return Err("the fingertip data do not determine R and y_C (singular normal equations)".into());
            };
            let trial = p + step;
            if let Ok(tp) = predict(base, &trial, samples) {
                let c1 = cost(&tp, samples);
                if c1 <= c0 {
                    let done = step[0].abs() < 1e-12 && step[1].abs() < 1e-12;
                    p = trial;
                    pred = tp;
                    c0 = c1;
                    lambda = (lambda * 0.3).max(1e-9);
                    improved = true;
                    if done {
                        return finish(p, &pred, samples, &jtj, base);
                    }
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    finish(p, &pred, samples, &jtj, base)
}

#[allow(non_snake_case)]
fn finish(
    p: Vector3<f64>,
    pred: &[f64],
    samples: &[(f64, f64)],
    jtj: &Matrix3<f64>,
    base: &Linkage<f64>,
) -> Result<KinematicsFit, String> {
    let n = samples.len();
    let sse = cost(pred, samples);
    let sigma2 = sse / (n - 3) as f64;
    let cov = jtj
        .try_inverse()
        .ok_or("the fingertip data do not determine R and y_C (singular normal equations)")?;
    for (k, (name, nominal)) in [("R", base.R), ("y_C", base.y_C)].into_iter().enumerate() {
        if !((p[k] / nominal - 1.0).abs() <= MAX_CHANGE) {
            return Err(format!(
                "the fitted {name} = {:.3} mm is more than {:.0} % from the drawing's {:.3} mm; check that the file's x_f is the fingertip's position along x and y the slider's travel",
                p[k] * 1e3,
                MAX_CHANGE * 100.0,
                nominal * 1e3
            ));
        }
    }
    // (prediction, measurement) pairs against the identity: R and rms of
    // measured against predicted x, as every other fit reports them.
    let pairs: Vec<(f64, f64)> = pred.iter().zip(samples).map(|(&p, s)| (p, s.1)).collect();
    let quality = estimator::calibration::quality(&pairs, |_| true, |p| p);
    Ok(KinematicsFit {
        R: p[0],
        R_se: (sigma2 * cov[(0, 0)]).sqrt(),
        y_C: p[1],
        y_C_se: (sigma2 * cov[(1, 1)]).sqrt(),
        offset: p[2],
        quality,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(l: &Linkage<f64>, c: f64) -> Vec<(f64, f64)> {
        let fixed = l.fixed_angles();
        (-8..=9)
            .map(|k| {
                let y = k as f64 * 1e-3;
                (y, l.point_of_y(&fixed, y).unwrap().x_f(l) + c)
            })
            .collect()
    }

    #[test]
    fn recovers_a_perturbed_geometry_from_exact_data() {
        let nominal = estimator::Params::<f64>::default().linkage;
        let truth = Linkage { R: nominal.R * 1.006, y_C: nominal.y_C * 0.995, ..nominal };
        let fit = fit(&curve(&truth, 3.2e-3), &nominal).unwrap();
        assert!((fit.R - truth.R).abs() < 1e-9, "R {} vs {}", fit.R, truth.R);
        assert!((fit.y_C - truth.y_C).abs() < 1e-9, "y_C {} vs {}", fit.y_C, truth.y_C);
        assert!((fit.offset - 3.2e-3).abs() < 1e-9);
        assert!(fit.quality.rms < 1e-10 && fit.quality.r > 0.999_999);
    }

    #[test]
    fn the_fitted_transmission_matches_under_indicator_noise() {
        // A 0.01 mm dial indicator: the slope dx_f/dy, what F_e depends on,
        // must come out within a few tenths of a percent over the stroke.
        let nominal = estimator::Params::<f64>::default().linkage;
        let truth = Linkage { R: nominal.R * 0.996, y_C: nominal.y_C * 1.004, ..nominal };
        let mut data = curve(&truth, -1e-3);
        for (i, s) in data.iter_mut().enumerate() {
            s.1 = (s.1 / 1e-5).round() * 1e-5 + if i % 2 == 0 { 2e-6 } else { -2e-6 };
        }
        let fit = fit(&data, &nominal).unwrap();
        let got = Linkage { R: fit.R, y_C: fit.y_C, ..nominal };
        for y in [-6e-3, 0.0, 6e-3] {
            let slope = |l: &Linkage<f64>| {
                let f = l.fixed_angles();
                let h = 1e-5;
                (l.point_of_y(&f, y + h).unwrap().x_f(l) - l.point_of_y(&f, y - h).unwrap().x_f(l)) / (2.0 * h)
            };
            let (a, b) = (slope(&got), slope(&truth));
            assert!((a / b - 1.0).abs() < 3e-3, "dx_f/dy at y = {y}: {a} vs {b}");
        }
    }

    #[test]
    fn refuses_with_the_reason() {
        let nominal = estimator::Params::<f64>::default().linkage;
        let few = curve(&nominal, 0.0)[..3].to_vec();
        assert!(fit(&few, &nominal).unwrap_err().contains("too few points: 3"));
        let fixed = nominal.fixed_angles();
        let short: Vec<_> = (-4..=4)
            .map(|k| {
                let y = k as f64 * 0.25e-3;
                (y, nominal.point_of_y(&fixed, y).unwrap().x_f(&nominal))
            })
            .collect();
        assert!(fit(&short, &nominal).unwrap_err().contains("spans only 2.00 mm"));
        let mut far = curve(&nominal, 0.0);
        far[4].0 = 0.5;
        assert!(fit(&far, &nominal).unwrap_err().contains("index 4: y = 500.000 mm is beyond the reach"));
        let mut nan = curve(&nominal, 0.0);
        nan[2].1 = f64::NAN;
        assert!(fit(&nan, &nominal).unwrap_err().contains("index 2"));
        // Millimetres, written as if they were metres: far beyond the drawing.
        let scaled: Vec<_> = curve(&nominal, 0.0).into_iter().map(|(y, x)| (y, x * 3.0)).collect();
        let e = fit(&scaled, &nominal).unwrap_err();
        assert!(e.contains("from the drawing") || e.contains("beyond the reach"), "{e}");
    }
}
