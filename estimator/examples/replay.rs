//! Replays a recorded co-simulation (a `target/demo/<scenario>.csv` written by
//! `tests/fmpy/demo.py`) through the estimator and prints the whole-run
//! figures against the plant's ground truth. A development tool: the plant in
//! the demo scenarios is driven from its own sensor P1, never from the
//! estimator (except `force_control`), so a replay sees exactly the inputs
//! the FMU saw.
//!
//! ```text
//! cargo run --release -p mechanoreception-estimator --example replay -- \
//!     target/demo/contact_loss.csv [target/demo/calibration.toml] [name=value ...]
//! ```
use estimator::params::ParamValue;
use estimator::{Estimator, Input, Params};
use std::collections::HashMap;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let csv = std::fs::read_to_string(&args[0]).expect("csv");
    let mut p = Params::<f64>::default();
    p.gauge_inputs = true;
    for a in &args[1..] {
        if a.ends_with(".toml") {
            let text = std::fs::read_to_string(a).expect("toml");
            for line in text.lines() {
                let Some((k, v)) = line.split_once('=') else { continue };
                let (k, v) = (k.trim(), v.split('#').next().unwrap().trim());
                let x: f64 = match v.parse() {
                    Ok(x) => x,
                    Err(_) => {
                        if k == "tare_at_init" {
                            p.calib.tare_at_init = v == "true";
                        }
                        continue;
                    }
                };
                match k {
                    "S" => p.calib.S = x,
                    "P0" => p.calib.P0 = x,
                    "tau_th" => p.calib.tau_th = x,
                    "S1" => p.calib.S1 = x,
                    "k_a" => p.calib.k_a = x,
                    "k1" => p.calib.k1 = x,
                    "k3" => p.calib.k3 = x,
                    "k5" => p.calib.k5 = x,
                    "spring_model" => {
                        p.calib.spring_model = match x as i32 {
                            0 => estimator::estimator::SpringKind::Linear,
                            1 => estimator::estimator::SpringKind::Analytic,
                            _ => estimator::estimator::SpringKind::OddPolynomial,
                        }
                    }
                    _ => {}
                }
            }
        } else if let Some((k, v)) = a.split_once('=') {
            let x: f64 = v.parse().expect("number");
            match k {
                "K_O" => p.observer.K_O = x,
                "K_max" => p.observer.K_max = x,
                "omega_max" => p.observer.omega_max = x,
                "omega_v" => p.observer.omega_v = x,
                "n_sigma" => p.observer.n_sigma = x,
                "sigma_model" => p.observer.sigma_model = x,
                "band" => p.stop.band = x,
                "hold" => p.stop.hold = x,
                "hysteresis" => p.detect.hysteresis = x,
                "mu_cd" => p.detect.mu_cd = x,
                "debounce" => p.detect.debounce = x,
                "mu_cld" => p.detect.mu_cld = x,
                "tau_fdot" => p.detect.tau_fdot = x,
                // Any other parameter by its FMI name (detect.onset_sigmas=0),
                // through the schema's own by-name table.
                _ => {
                    if !p.set(k, ParamValue::Real(x)) {
                        panic!("unknown {k}")
                    }
                }
            }
        }
    }
    let mut lines = csv.lines();
    let head: HashMap<&str, usize> = lines
        .next()
        .unwrap()
        .split(',')
        .enumerate()
        .map(|(i, n)| (n, i))
        .collect();
    let col = |n: &str| *head.get(n).unwrap_or_else(|| panic!("no column {n}"));
    let (ct, cp1, cp2, ci, ce, cg) = (
        col("t"),
        col("ein.P1"),
        col("ein.P2"),
        col("ein.valve_inflate"),
        col("ein.valve_exhaust"),
        col("ein.gravity_dir"),
    );
    let (cf, cy, cc) = (col("true_F_e"), col("true_y"), col("true_contact"));
    let mut est = Estimator::new(p).expect("params");
    let mut rows = Vec::new();
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let input = Input {
            p1: v[cp1],
            p2: v[cp2],
            valve_inflate: v[ci] != 0.0,
            valve_exhaust: v[ce] != 0.0,
            gravity_dir: v[cg],
            dt: 1e-3,
        };
        let o = est.step(&input);
        rows.push((v[ct], o, v[cf], v[cy], v[cc] != 0.0));
    }
    let first = rows.iter().position(|r| r.4).unwrap_or(0);
    let w = &rows[first..];
    let e: Vec<f64> = w.iter().map(|r| r.1.F_e - r.2).collect();
    let n = e.len() as f64;
    let mean = e.iter().sum::<f64>() / n;
    let std = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    let mut a: Vec<f64> = e.iter().map(|x| x.abs()).collect();
    a.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let p99 = a[((n * 0.99) as usize).min(a.len() - 1)];
    let cov = w.iter().filter(|r| (r.1.F_e - r.2).abs() <= 2.0 * r.1.F_e_sigma).count() as f64 / n;
    println!("coverage ±2σ {:.3}", cov);
    let imax = e.iter().enumerate().max_by(|x, y| x.1.abs().partial_cmp(&y.1.abs()).unwrap()).unwrap().0;
    let ye: Vec<f64> = rows.iter().map(|r| (r.1.y - r.3).abs()).collect();
    println!(
        "F_e error from first contact (t = {:.3} s): max {:.3} N at t = {:.3}, p99 {:.3}, std {:.3}, mean {:.3}; y err max {:.3} mm mean {:.4} mm",
        rows[first].0,
        a[a.len() - 1],
        w[imax].0,
        p99,
        std,
        mean,
        ye.iter().cloned().fold(0.0, f64::max) * 1e3,
        ye.iter().sum::<f64>() / ye.len() as f64 * 1e3
    );
    // Onset latency: true force above μ_cd → contact, per true-contact episode;
    // false contacts: contact episodes without any true contact.
    let mu_cd = est.params().detect.mu_cd;
    let (mut lat, mut false_c) = (Vec::new(), 0);
    let mut k = 0;
    while k < rows.len() {
        if rows[k].4 && (k == 0 || !rows[k - 1].4) {
            let mut j = k;
            let mut cross = None;
            while j < rows.len() && rows[j].4 {
                if cross.is_none() && rows[j].2 > mu_cd {
                    cross = Some(j);
                }
                if let Some(c) = cross {
                    if rows[j].1.contact {
                        lat.push(((rows[j].0 - rows[c].0) * 1e3).round());
                        break;
                    }
                }
                j += 1;
            }
        }
        if rows[k].1.contact && (k == 0 || !rows[k - 1].1.contact) {
            let mut j = k;
            let mut any = false;
            while j < rows.len() && rows[j].1.contact {
                any |= rows[j].4;
                j += 1;
            }
            false_c += (!any) as usize;
        }
        k += 1;
    }
    println!("onset latencies {lat:?} ms, false contacts {false_c}");
    // Events.
    let mut prev = (false, false, false);
    for r in &rows {
        let now = (r.1.contact, r.1.contact_lost, r.4);
        if now != prev {
            println!(
                "t = {:.3}: contact {} lost {} true_contact {} F_e {:.2} true {:.2} y {:.2} mm",
                r.0, now.0 as u8, now.1 as u8, now.2 as u8, r.1.F_e, r.2, r.1.y * 1e3
            );
        }
        prev = now;
    }
    if std::env::var("DUMP").is_ok() {
        for r in &rows {
            println!("{:.3},{:.4},{:.4},{:.5},{},{},{:.3}", r.0, r.1.F_e, r.2, r.1.y * 1e3, r.1.contact as u8, r.1.at_stop as u8, r.1.F_e_sigma);
        }
    }
}
