//! # mechanoreception-mcu
//!
//! The estimator's C API (`capi/include/mechanoreception.h`) as a `no_std`
//! static library for a Cortex-M4F: build with
//! `cargo build --release -p mechanoreception-mcu --target thumbv7em-none-eabihf`
//! and link `target/thumbv7em-none-eabihf/release/libmechanoreception_mcu.a`.
//! Firmware uses the `mech_estimator_f32_*` functions (single-precision FPU);
//! the f64 ones are there too and are dropped by the linker's
//! `--gc-sections` when unused.
//!
//! The functions are the rlib `mechanoreception-capi-core` (`capi-core/`),
//! without its `std` feature, the same crate the host's C library wraps: one
//! header and one behaviour for host and MCU. This crate adds only what a
//! bare-metal static library needs, the panic handler. (It cannot depend on
//! `capi/` itself: cargo builds every crate type of a dependency, and that
//! crate's staticlib cannot link for a bare-metal target.)
//!
//! The panic handler parks the core in a loop. The estimator does not panic on
//! data (bad samples are flagged, bad parameters refused), so reaching it means
//! a bug; a watchdog resets the controller.
#![cfg_attr(target_os = "none", no_std)]

pub use capi_core::*;

#[cfg(target_os = "none")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
