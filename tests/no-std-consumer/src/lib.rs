//! A `#![no_std]` consumer of the generated code (filled by the macro work).
#![no_std]
