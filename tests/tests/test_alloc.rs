//! A counting global allocator: 1e6 calls of the generated `step`, `control` and `observe`
//! allocate zero bytes.
#![allow(unsafe_code)] // the one `unsafe impl GlobalAlloc`; see tests/Cargo.toml

use ftofc_runtime::ftofc;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: forwards every call unchanged to `System`, which upholds the `GlobalAlloc` contract;
// the counter is a const-initialized thread-local `Cell` (no allocation, no reentrancy).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATED.with(|c| c.set(c.get() + layout.size()));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[ftofc(p = 2, spec = "../specs/example1.toml")]
struct Loop;

#[ftofc(p = 4, float = f32)]
struct Loop4;

#[ftofc(p = 4)]
struct Loop4d;

fn allocated() -> usize {
    ALLOCATED.with(Cell::get)
}

#[test]
fn a_million_steps_allocate_nothing() {
    // The counter works: a Vec is seen.
    let before = allocated();
    let v = std::hint::black_box(vec![0u8; 100]);
    assert!(allocated() >= before + 100);
    drop(v);

    let mut c = Loop::new();
    let d4 = ftofc_runtime::Design::from_parts(ftofc_runtime::DesignParts {
        p: 4,
        l: &[1.0, 2.0, 3.0, 4.0, 5.0],
        gain_polynomials: &[&[1.0; 2], &[1.0; 3], &[1.0; 4], &[1.0; 5], &[1.0; 6]],
        a: &[1.0, 2.0, 3.0],
        ..ftofc_runtime::DesignParts::EMPTY
    })
    .unwrap();
    let mut c4 = Loop4::new(&d4).unwrap();
    let start = allocated();
    let mut x = [1.0f64, -1.0];
    for k in 0..1_000_000u32 {
        let u = c.step(std::hint::black_box(x[0]));
        let t = f64::from(k) * 1e-4;
        x = [
            x[0] + 1e-4 * x[1],
            x[1] + 1e-4 * (u + (t.sin() + t.cos()) / 2.0),
        ];
        std::hint::black_box(c4.step(std::hint::black_box(0.1)));
        // The split entry points: control, then observe with the applied input.
        let u4 = c4.control(std::hint::black_box(0.2));
        c4.observe(0.2, std::hint::black_box(u4.clamp(-1.0, 1.0)));
    }
    std::hint::black_box(c.estimates());
    assert_eq!(allocated() - start, 0, "bytes allocated during 1e6 steps");
}

#[test]
fn setpoint_and_period_variants_allocate_nothing() {
    let d = ftofc_runtime::Design::from_parts(ftofc_runtime::DesignParts {
        p: 4,
        dt: 1e-3,
        t_o: 0.5,
        t_c: 0.5,
        l: &[1.0, 2.0, 3.0, 4.0, 5.0],
        gain_polynomials: &[&[1.0; 2], &[1.0; 3], &[1.0; 4], &[1.0; 5], &[1.0; 6]],
        a: &[1.0, 2.0, 3.0],
        dt_range: Some([5e-4, 2e-3]),
        du_max: Some(100.0),
        ..ftofc_runtime::DesignParts::EMPTY
    })
    .unwrap();
    let mut c = Loop4d::new(&d).unwrap();
    let start = allocated();
    for k in 0..200_000u32 {
        let t = f64::from(k) * 1e-3;
        let h = std::hint::black_box(5e-4 + f64::from(k % 16) * 1e-4);
        let r = [t.sin(), t.cos(), -t.sin(), -t.cos(), t.sin()];
        std::hint::black_box(c.step_trajectory_with_period(0.1, r, h));
        std::hint::black_box(c.step_tracking(0.1, r[0]));
        std::hint::black_box(c.try_step_with_period(f64::NAN, h).is_err());
        let u = c.control_tracking_with_period(0.1, r[0], h);
        c.observe_tracking_with_period(0.1, r[0], u, h);
        if k % 50_000 == 0 {
            c.reset_to(0.1);
        }
    }
    std::hint::black_box(c.estimates());
    assert_eq!(
        allocated() - start,
        0,
        "bytes allocated by the setpoint variants"
    );
}
