//! Firmware (thumbv7em-none-eabihf: `run` over semihosting, then a semihosting exit) and, the
//! same library code, host binary (`run` to stdout).
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]
#![forbid(unsafe_code)]

#[cfg(target_os = "none")]
mod firmware {
    use cortex_m_rt::entry;
    use cortex_m_semihosting::{debug, hio};

    #[entry]
    fn main() -> ! {
        let ok = match hio::hstdout() {
            Ok(mut out) => ftofc_m4f::run(&mut out).is_ok(),
            Err(()) => false,
        };
        debug::exit(if ok {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
        loop {}
    }

    /// A panic (none is expected: the generated code has no panic path) ends the QEMU run
    /// with a failure exit code instead of hanging.
    #[panic_handler]
    fn panic(_: &core::panic::PanicInfo) -> ! {
        debug::exit(debug::EXIT_FAILURE);
        loop {}
    }
}

#[cfg(not(target_os = "none"))]
fn main() {
    use std::io::Write as _;
    let mut text = String::new();
    if ftofc_m4f::run(&mut text).is_err() {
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
