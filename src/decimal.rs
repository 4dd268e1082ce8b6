//! Numbers in messages and names, written without core's float formatting (14 KB of WebAssembly).

use std::fmt;

/// An `f64` as `{}` writes it: `300`, `0.1`, `-0`, `1000000000000000000000`, `NaN`, `inf`.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("NaN");
        }
        if x.is_infinite() {
            return f.write_str(if x < 0.0 { "-inf" } else { "inf" });
        }
        // serde_json writes `-1.5e-7`, `1e21`, `300.0`: a mantissa and a power of ten.
        let text = serde_json::to_string(&x).unwrap_or_default();
        let (negative, text) = match text.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, text.as_str()),
        };
        let (mantissa, exp) = match text.split_once(['e', 'E']) {
            Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
            None => (text, 0),
        };
        let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        // The digits, and the decimal point after `point` of them (a leading zero moves it).
        let all = format!("{whole}{fraction}");
        let trimmed = all.trim_start_matches('0');
        let point = whole.len() as i32 + exp - (all.len() - trimmed.len()) as i32;
        let digits = trimmed.trim_end_matches('0');
        let mut out = String::new();
        if negative {
            out.push('-');
        }
        if digits.is_empty() {
            out.push('0');
        } else if point <= 0 {
            out.push_str("0.");
            out.extend(std::iter::repeat_n('0', (-point) as usize));
            out.push_str(digits);
        } else if point as usize >= digits.len() {
            out.push_str(digits);
            out.extend(std::iter::repeat_n('0', point as usize - digits.len()));
        } else {
            out.push_str(&digits[..point as usize]);
            out.push('.');
            out.push_str(&digits[point as usize..]);
        }
        f.write_str(&out)
    }
}

/// A number with `n` decimals, rounded half to even: `{:.N}` for messages (a value within an
/// ulp of a tie may round the other way from core's exact decimal expansion).
#[derive(Clone, Copy, Debug)]
pub struct Fixed(pub f64, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Fixed(x, n) = *self;
        let scale = 10f64.powi(n as i32);
        let scaled = libm::rint(x * scale);
        if !scaled.is_finite() || scaled.abs() >= 9.0e15 {
            return Num(x).fmt(f);
        }
        let units = scaled.abs() as u64;
        let sign = if scaled < 0.0 || (scaled == 0.0 && x.is_sign_negative()) { "-" } else { "" };
        let divisor = 10u64.pow(n as u32);
        if n == 0 {
            write!(f, "{sign}{units}")
        } else {
            write!(f, "{sign}{}.{:0n$}", units / divisor, units % divisor)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num_writes_what_display_writes() {
        let mut next = crate::testing::xorshift(0x9e37_79b9_7f4a_7c15);
        let special = [0.0, -0.0, 1.0, 300.0, 0.1, 1e21, 1e22, 1.5e-7, 123456.789, 1e-300, 5e-324, f64::MAX];
        for x in special {
            assert_eq!(Num(x).to_string(), format!("{x}"));
        }
        for _ in 0..1_000_000 {
            // Sizes and angles as people type them: the same text as `{}`.
            let bits = next();
            let typed =
                (bits % 10_000_000) as f64 / [1.0, 8.0, 10.0, 100.0, 1000.0][(bits >> 40) as usize % 5];
            let typed = if bits >> 63 == 1 { -typed } else { typed };
            assert_eq!(Num(typed).to_string(), format!("{typed}"));
            // Any double: its digits read back as itself, written without an exponent (where 17
            // digits are needed, the last may differ from core's choice among those that do).
            let x = f64::from_bits(next());
            if x.is_finite() {
                let text = Num(x).to_string();
                assert_eq!(text.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{text}");
                assert!(!text.contains('e'));
                assert_eq!(text.len(), format!("{x}").len(), "{text} {x}");
            }
        }
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(f64::NEG_INFINITY).to_string(), "-inf");
    }

    #[test]
    fn fixed_rounds_to_its_decimals() {
        assert_eq!(Fixed(1.04, 1).to_string(), "1.0");
        assert_eq!(Fixed(2.25, 1).to_string(), "2.2");
        assert_eq!(Fixed(0.00012, 4).to_string(), "0.0001");
        assert_eq!(Fixed(-3.6, 0).to_string(), "-4");
        assert_eq!(Fixed(1800.0, 0).to_string(), "1800");
        assert_eq!(Fixed(-0.01, 1).to_string(), "-0.0");
    }
}
