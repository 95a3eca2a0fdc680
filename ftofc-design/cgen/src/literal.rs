//! C99 floating literals that are exactly the value: hexadecimal significand and binary
//! exponent (C99 6.4.4.2), `f` suffix for `float`. The shortest round-trip decimal goes in a
//! comment beside it, for the reader.

use crate::CFloat;

/// The exact C literal of `v` in `float` (which `v` must be representable in: a widened
/// `f32` for [`CFloat::F32`]); `None` for an infinity or a NaN, which have no literal.
pub fn exact(v: f64, float: CFloat) -> Option<String> {
    if !v.is_finite() {
        return None;
    }
    let sign = if v.is_sign_negative() { "-" } else { "" };
    let body = match float {
        CFloat::F64 => {
            let bits = v.to_bits();
            let exp = ((bits >> 52) & 0x7ff) as i32;
            let mant = bits & ((1u64 << 52) - 1);
            hex(exp, mant, 52, 1023)
        }
        CFloat::F32 => {
            #[allow(clippy::cast_possible_truncation)]
            let bits = (v as f32).to_bits();
            let exp = ((bits >> 23) & 0xff) as i32;
            let mant = u64::from(bits & ((1u32 << 23) - 1)) << 1;
            format!("{}f", hex(exp, mant, 24, 127))
        }
    };
    Some(format!("{sign}{body}"))
}

/// `0x1.MMMp+E` (normal) or `0x0.MMMp-BIAS+1` (subnormal, zero) for a biased exponent and a
/// fraction of `bits` bits (a multiple of 4), trailing zero digits dropped.
fn hex(exp: i32, mant: u64, bits: u32, bias: i32) -> String {
    let (lead, e) = if exp == 0 {
        (0, if mant == 0 { 0 } else { 1 - bias })
    } else {
        (1, exp - bias)
    };
    let digits = (bits / 4) as usize;
    let frac = format!("{mant:0digits$x}");
    let frac = frac.trim_end_matches('0');
    let dot = if frac.is_empty() {
        String::new()
    } else {
        format!(".{frac}")
    };
    format!("0x{lead}{dot}p{e:+}")
}

/// The shortest decimal that round-trips to `v` in the float type (Rust's `Display`).
pub fn decimal(v: f64, float: CFloat) -> String {
    #[allow(clippy::cast_possible_truncation)]
    match float {
        CFloat::F64 => format!("{v:e}"),
        CFloat::F32 => format!("{:e}", v as f32),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads a literal back (an independent parser of the hex form).
    fn parse(lit: &str) -> f64 {
        let lit = lit.trim_end_matches('f');
        let (neg, lit) = match lit.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, lit),
        };
        let lit = lit.strip_prefix("0x").unwrap();
        let (sig, exp) = lit.split_once('p').unwrap();
        let (int, frac) = sig.split_once('.').unwrap_or((sig, ""));
        let mut m = u64::from_str_radix(int, 16).unwrap() as f64;
        let mut scale = 1.0 / 16.0;
        for c in frac.chars() {
            m += f64::from(c.to_digit(16).unwrap()) * scale;
            scale /= 16.0;
        }
        let e: i32 = exp.parse().unwrap();
        let v = m * 2f64.powi(e.max(-1000)) * 2f64.powi((e - e.max(-1000)).min(0));
        if neg {
            -v
        } else {
            v
        }
    }

    #[test]
    fn literals_are_exact() {
        let cases = [
            1.0,
            -1.0,
            0.1,
            1e-4,
            -26.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            3.0e-310,
            0.0,
        ];
        for v in cases {
            let l = exact(v, CFloat::F64).unwrap();
            assert_eq!(parse(&l).to_bits(), v.to_bits(), "{v}: {l}");
            let s = v as f32;
            let Some(l) = exact(f64::from(s), CFloat::F32) else {
                assert!(s.is_infinite(), "{v}");
                continue;
            };
            assert!(l.ends_with('f'));
            assert_eq!((parse(&l) as f32).to_bits(), s.to_bits(), "{s}: {l}");
        }
        assert_eq!(exact(1.0, CFloat::F64).unwrap(), "0x1p+0");
        assert_eq!(exact(-0.5, CFloat::F32).unwrap(), "-0x1p-1f");
        assert_eq!(exact(0.1, CFloat::F32).unwrap(), "0x1.99999ap-4f");
        assert_eq!(exact(-0.0, CFloat::F64).unwrap(), "-0x0p+0");
        assert_eq!(exact(f64::INFINITY, CFloat::F64), None);
    }
}
