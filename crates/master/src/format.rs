//! Numbers as the CLI prints them: a given count of significant digits, an exponent only when the
//! number is very large or small (like C's `%g`), so no value prints with 300 digits; quantities
//! with an SI prefix on their unit (`1.23 mN`) where the unit takes one.

/// `word` after its indefinite article: "an Integer", "an input", "a Real".
pub fn a(word: impl std::fmt::Display) -> String {
    let word = word.to_string();
    let an = word.starts_with(['a', 'e', 'i', 'o', 'u', 'A', 'E', 'I', 'O', 'U']);
    format!("{} {word}", if an { "an" } else { "a" })
}

/// `x` to `digits` significant digits, trailing zeros dropped; scientific notation (`4.5e-7`)
/// outside [1e-4, 10^digits), as `%g` does.
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".into(); // -0 too
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let digits = digits.max(1);
    // the exponent after rounding to `digits` (9.996 to 3 digits is 1.00e1)
    let scientific = format!("{:.*e}", digits - 1, x);
    let (mantissa, exponent) = scientific.split_once('e').expect("`{:e}` has an exponent");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    if exponent < -4 || exponent >= digits as i32 {
        format!("{}e{exponent}", trim_zeros(mantissa))
    } else {
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}")).to_owned()
    }
}

fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

/// A number in a message (times, steps): nine significant digits, enough for a time in a run
/// of 1e8 steps, without the noise of a sum (`0.30000000000000004` prints as `0.3`).
pub fn number(x: f64) -> String {
    significant(x, 9)
}

/// Units that take an SI prefix (the first symbol of a compound unit takes it: mm/s, mN.m).
/// Not rad: a milliradian is rarely what one reads.
const PREFIXABLE: &[&str] = &["m", "N", "s", "V", "A", "W", "J", "Hz", "Pa"];
const PREFIXES: &[(i32, &str)] = &[
    (-12, "p"),
    (-9, "n"),
    (-6, "µ"),
    (-3, "m"),
    (0, ""),
    (3, "k"),
    (6, "M"),
    (9, "G"),
];

/// A value with its unit at three significant digits: `1.23 mN`, `-4.5 mm/s`, `4.5e-16 N` beyond
/// the prefixes. A unit without prefixes (kg, rad, deg) gets `%g` style: `0.0873 rad`, `1e-5 kg`;
/// a dimensionless value ("" or "1") the number alone.
pub fn quantity(x: f64, unit: &str) -> String {
    let head = unit.split(['/', '.']).next().unwrap_or("");
    // a value that rounds up to 1000 at three digits takes the next prefix
    let rounds_to_at_least = |e: i32| x.abs() >= 10f64.powi(e) * (1.0 - 5e-4);
    let prefixed = PREFIXABLE.contains(&head) && rounds_to_at_least(-12) && !rounds_to_at_least(12);
    match PREFIXES
        .iter()
        .rev()
        .find(|(e, _)| rounds_to_at_least(*e))
        .filter(|_| prefixed)
    {
        Some((exponent, prefix)) => {
            format!(
                "{} {prefix}{unit}",
                significant(x / 10f64.powi(*exponent), 3)
            )
        }
        None if unit.is_empty() || unit == "1" => significant(x, 3),
        None => format!("{} {unit}", significant(x, 3)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_like_percent_g() {
        assert_eq!(significant(1.23456, 3), "1.23");
        assert_eq!(significant(0.000123456, 3), "0.000123");
        assert_eq!(significant(0.0000123456, 3), "1.23e-5");
        assert_eq!(significant(123456.0, 3), "1.23e5");
        assert_eq!(significant(100.0, 3), "100");
        assert_eq!(significant(9.996, 3), "10");
        assert_eq!(significant(-2.5, 3), "-2.5");
        assert_eq!(significant(0.0, 3), "0");
        assert_eq!(significant(-0.0, 3), "0");
        assert_eq!(significant(f64::NAN, 3), "NaN");
        assert_eq!(significant(f64::INFINITY, 3), "inf");
        assert_eq!(significant(1e300, 3), "1e300");
        assert_eq!(significant(f64::MAX, 9), "1.79769313e308");
        assert_eq!(significant(5e-324, 3), "4.94e-324");
    }

    #[test]
    fn numbers_in_messages_lose_the_noise_of_sums() {
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(1234.5678), "1234.5678");
        assert_eq!(number(1e-12), "1e-12");
        assert_eq!(number(1.5e12), "1.5e12");
        assert!(number(-f64::MAX).len() < 20);
    }

    #[test]
    fn quantities_carry_an_si_prefix() {
        assert_eq!(quantity(1.2345e-3, "N"), "1.23 mN");
        assert_eq!(quantity(4.5e-7, "N"), "450 nN");
        assert_eq!(quantity(4.5e-16, "N"), "4.5e-16 N");
        assert_eq!(quantity(-0.0072, "m"), "-7.2 mm");
        assert_eq!(quantity(0.2, "m/s"), "200 mm/s");
        assert_eq!(quantity(0.999_96, "m"), "1 m");
        assert_eq!(quantity(1500.0, "m"), "1.5 km");
        assert_eq!(quantity(1e300, "m"), "1e300 m");
        assert_eq!(quantity(999.96e9, "m"), "1e12 m");
        assert_eq!(quantity(0.0, "m"), "0 m");
        assert_eq!(quantity(0.0873, "rad"), "0.0873 rad");
        assert_eq!(quantity(1e-4, "kg"), "0.0001 kg");
        assert_eq!(quantity(3.0, ""), "3");
        assert_eq!(quantity(3.0, "1"), "3");
        assert_eq!(quantity(1e-5, "kg"), "1e-5 kg");
        assert_eq!(quantity(f64::NAN, "N"), "NaN N");
    }
}
