//! 64 GripperPlant instances stepped on 8 threads at once give bit for bit
//! the results of the same instances run one after another (the plant keeps
//! all of its state, noise generator included, in the instance).
use conformance::fmi2::{Api, Harness};
use gripper_plant::fmu::VARIABLES;
use gripper_plant::*;

static API: Api = conformance::fmi2_api!();

const INSTANCES: usize = 64;
const THREADS: usize = 8;
const STEPS: usize = 300;

fn vr(name: &str) -> u32 {
    fmi2::variables::by_name(VARIABLES, name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

struct Vrs {
    inflate: u32,
    exhaust: u32,
    present: u32,
    half_width: u32,
    outputs: Vec<u32>,
}

fn vrs() -> Vrs {
    Vrs {
        inflate: vr("valve_inflate"),
        exhaust: vr("valve_exhaust"),
        present: vr("object_present"),
        half_width: vr("object_half_width"),
        outputs: ["P1", "P2", "true_y", "true_x_f", "true_F_e", "true_T1"]
            .iter()
            .map(|n| vr(n))
            .collect(),
    }
}

fn make(k: usize, v: &Vrs) -> Harness {
    let h = Harness::new(&API, &format!("plant {k}"), &guid(), None);
    h.init();
    // Each instance grasps an object of its own width, so the runs differ.
    h.ok(h.set_bool(v.present, true));
    h.ok(h.set_real(v.half_width, 0.02 + 1e-4 * k as f64));
    h
}

/// One step of instance `k` with a valve schedule of its own; the outputs' bits.
fn step(h: &Harness, v: &Vrs, k: usize, j: usize) -> Vec<u64> {
    let phase = (j + 7 * k) % 120;
    h.ok(h.set_bool(v.inflate, phase < 40));
    h.ok(h.set_bool(v.exhaust, phase >= 90));
    h.ok(h.step(j as f64 * 1e-3, 1e-3));
    v.outputs.iter().map(|&r| h.real(r).to_bits()).collect()
}

#[test]
fn threads_give_the_sequential_results_bit_for_bit() {
    let v = vrs();
    let sequential = conformance::assert_threads_match_sequential(
        INSTANCES,
        THREADS,
        STEPS,
        |k| make(k, &v),
        |h, k, j| step(h, &v, k, j),
    );
    assert_ne!(
        sequential[0], sequential[1],
        "the instances must differ, or equality proves nothing"
    );
}
