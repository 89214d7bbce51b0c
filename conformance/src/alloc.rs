//! A global allocator that counts the allocations of each thread, for the
//! tests that a communication step allocates nothing. It sees every
//! allocation of the test binary, the FMU's included (an FMU linked as an
//! rlib shares the binary's allocator; a dlopened one would not). Install
//! it in the test binary with one line:
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOCATOR: conformance::alloc::Counting = conformance::alloc::Counting;
//! ```
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts per thread, so that the test harness's other threads cannot
/// disturb a count.
pub struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        count_one();
        System.realloc(p, layout, size)
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        System.dealloc(p, layout)
    }
}

/// `f`'s result and the allocations it made on this thread; always 0 unless
/// [`Counting`] is the binary's global allocator (the callers check that
/// the counter sees a known allocation first).
pub fn allocations<R>(f: impl FnOnce() -> R) -> (R, u64) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = f();
    (r, ALLOCATIONS.with(Cell::get) - before)
}
