//! Shared helpers of the FMU's integration tests (each test binary uses a
//! different subset).
#![allow(dead_code)]

pub mod vrs;

/// One sample of `capi/examples/data/grasp.csv` (1 kHz, columns t_s, p1_Pa,
/// p2_Pa, valve_inflate, valve_exhaust, y_true_m, F_e_true_N): P1, P2 in Pa
/// (absolute), the two valves.
pub struct Sample {
    pub p: [f64; 2],
    pub valves: [bool; 2],
}

/// The recorded grasp of the C API example: inflation, contact, exhaust.
pub fn grasp() -> Vec<Sample> {
    include_str!("../../../capi/examples/data/grasp.csv")
        .lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let num = |i: usize| -> f64 { f[i].parse().unwrap_or_else(|e| panic!("{line}: {e}")) };
            Sample {
                p: [num(1), num(2)],
                valves: [f[3] == "1", f[4] == "1"],
            }
        })
        .collect()
}
