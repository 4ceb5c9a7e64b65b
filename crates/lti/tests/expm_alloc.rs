//! `expm_into` with a warm workspace must not allocate (it is reused by simulation).
//! A counting global allocator observes the allocations of this test's thread only.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use faer::Mat;
use s2c_lti::{expm_into, ExpmWorkspace};

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn warm_workspace_does_not_allocate() {
    for n in [2usize, 5, 12] {
        // Norms from 0.01 to ~50 cover every Padé degree and the squaring branch.
        let mats: Vec<Mat<f64>> = [0.01, 0.2, 0.8, 2.0, 50.0]
            .iter()
            .map(|&s| {
                Mat::from_fn(n, n, |i, j| {
                    s * (((i * 7 + j * 3) % 5) as f64 - 2.0) / n as f64
                })
            })
            .collect();
        let mut ws = ExpmWorkspace::new(n);
        let mut out = Mat::<f64>::zeros(n, n);
        expm_into(mats[0].as_ref(), out.as_mut(), &mut ws).unwrap(); // warm-up
        let before = COUNT.with(Cell::get);
        for m in &mats {
            expm_into(m.as_ref(), out.as_mut(), &mut ws).unwrap();
        }
        let after = COUNT.with(Cell::get);
        assert_eq!(after - before, 0, "n = {n}: {} allocations", after - before);
        // The counter works: the one-shot form allocates its workspace and result.
        let _ = s2c_lti::expm(mats[1].as_ref()).unwrap();
        assert!(COUNT.with(Cell::get) > after);
    }
}
