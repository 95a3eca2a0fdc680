//! Firmware (thumbv7em-none-eabihf: [`ftofc_m4f::run`] over semihosting, then a semihosting
//! exit) and, the same library code, host binary ([`ftofc_m4f::run`] to stdout).
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]
#![forbid(unsafe_code)]

use ftofc_m4f::{Controller, HandWritten};

#[cfg(target_os = "none")]
mod firmware {
    use super::{Controller, HandWritten};
    use cortex_m_rt::entry;
    use cortex_m_semihosting::{debug, hio};

    #[entry]
    fn main() -> ! {
        // Where firmware keeps a controller that an interrupt handler steps: static RAM
        // (`.bss`). cortex-m-rt hands these to `main` as `&'static mut`, without `unsafe`.
        static mut GENERATED: Option<Controller> = None;
        static mut HAND: Option<HandWritten> = None;
        let gen = GENERATED.insert(Controller::new());
        let hand = HAND.insert(HandWritten::new(&Controller::DESIGN));
        let ok = match hio::hstdout() {
            Ok(mut out) => ftofc_m4f::run(&mut out, gen, hand).is_ok(),
            Err(()) => false,
        };
        debug::exit(if ok {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
        // Only reached if the debugger ignores the exit request.
        halt()
    }

    /// A panic (none is expected: the generated code has no panic path) ends the QEMU run
    /// with a failure exit code instead of hanging.
    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo) -> ! {
        debug::exit(debug::EXIT_FAILURE);
        halt()
    }

    fn halt() -> ! {
        loop {
            core::hint::spin_loop();
        }
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    use std::io::Write as _;
    let mut gen = Controller::new();
    let mut hand = HandWritten::new(&Controller::DESIGN);
    let mut text = String::new();
    if ftofc_m4f::run(&mut text, &mut gen, &mut hand).is_err() {
        std::process::exit(1);
    }
    let mut out = std::io::stdout().lock();
    if out
        .write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .is_err()
    {
        std::process::exit(2);
    }
}
