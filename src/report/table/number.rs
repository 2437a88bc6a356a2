//! Numbers as people read them: significant digits for peaks, times rounded to the
//! resolution of the time step that produced them.

/// `value` with `digits` significant digits, in plain decimals from 1e-5 to 1e9 (so a
/// force of 135.1161 kN reads `135.1` and an acceleration of 0.01752 m/s² `0.01752`),
/// in exponent notation outside; `0` for zero, `-` is for the caller to choose for none.
pub fn significant(value: f64, digits: usize) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == 0.0 {
        return "0".into();
    }
    let digits = digits.max(1);
    let magnitude = value.abs().log10().floor() as i32;
    if !(-5..9).contains(&magnitude) {
        return format!("{value:.*e}", digits - 1);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let text = format!("{value:.decimals$}");
    // Rounding may carry into a new digit (9.9996 -> 10.000): one decimal fewer then.
    let rounded: f64 = text.parse().unwrap_or(value);
    if rounded != 0.0 && (rounded.abs().log10().floor() as i32) > magnitude && decimals > 0 {
        return format!("{value:.*}", decimals - 1);
    }
    text
}

/// `value` to `digits` significant digits without trailing zeros: `60`, `27.78`, `100`.
pub fn plain(value: f64, digits: usize) -> String {
    let text = significant(value, digits);
    if text.contains('.') && !text.contains('e') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// The decimals that resolve a time step of `time_step_s` exactly: those it is written
/// with (5 ms -> 3, 1.5625 ms -> 7), at least those of its decade, at most 12. A step
/// time `k dt` then keeps its value and loses its float noise (`1.4000000000000001` ->
/// `1.4`); a time between steps (an interpolated contact loss) keeps a resolution finer
/// than the step.
pub fn time_decimals(time_step_s: f64) -> i32 {
    if !(time_step_s.is_finite() && time_step_s > 0.0) {
        return 9;
    }
    let decade = -time_step_s.log10().floor() as i32;
    let written = format!("{time_step_s}");
    let own = if written.contains('e') { 12 } else { written.split_once('.').map_or(0, |(_, d)| d.len()) as i32 };
    own.max(decade).clamp(0, 12)
}

/// `t_s` rounded to the decimals of [`time_decimals`] (NaN stays NaN).
pub fn round_time_s(t_s: f64, time_step_s: f64) -> f64 {
    if !t_s.is_finite() {
        return t_s;
    }
    let scale = 10f64.powi(time_decimals(time_step_s));
    (t_s * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_follow_the_magnitude() {
        assert_eq!(significant(135.1161, 4), "135.1");
        assert_eq!(significant(2.2690, 4), "2.269");
        assert_eq!(significant(0.017_52, 4), "0.01752");
        assert_eq!(significant(0.000_215_5, 3), "0.000216");
        assert_eq!(significant(-23.4973, 4), "-23.50");
        assert_eq!(significant(9.9996, 4), "10.00");
        assert_eq!(significant(0.0, 4), "0");
        assert_eq!(significant(1.5e-7, 3), "1.50e-7");
        assert_eq!(plain(60.0, 4), "60");
        assert_eq!(plain(27.7778, 4), "27.78");
        assert_eq!(plain(100.0, 4), "100");
    }

    #[test]
    fn times_lose_their_float_noise_and_keep_their_step() {
        // 280 steps of 5 ms: 1.4000000000000001 in binary floating point.
        let t = 280.0 * 0.005;
        assert_ne!(t, 1.4);
        assert_eq!(round_time_s(t, 0.005), 1.4);
        assert_eq!(format!("{}", round_time_s(t, 0.005)), "1.4");
        // A step of 0.2 ms keeps its fourth decimal.
        assert_eq!(round_time_s(0.1234 + 1e-15, 0.0002), 0.1234);
        assert_eq!(time_decimals(0.005), 3);
        assert_eq!(time_decimals(0.001), 3);
        assert_eq!(time_decimals(2e-4), 4);
        // A step from `max_advance_per_step` (1/32 m at 20 m/s): 1.5625 ms, seven decimals,
        // and step 1534 keeps its time exactly.
        assert_eq!(time_decimals(0.03125 / 20.0), 7);
        assert_eq!(round_time_s(1534.0 * (0.03125 / 20.0), 0.03125 / 20.0), 2.396875);
        // 2.5 ms: step 3 stays 7.5 ms, not 8 ms.
        assert_eq!(round_time_s(3.0 * 0.0025, 0.0025), 0.0075);
        // A step with no short decimal form: twelve decimals, noise still gone.
        assert_eq!(time_decimals(0.1 / 3.0), 12);
        assert!(round_time_s(f64::NAN, 0.005).is_nan());
    }
}
