//! Compact number formats for the tables.

/// Engineering notation with 4 significant figures: the exponent is a multiple of 3 and the
/// mantissa lies in 1..1000 ("8.000e9", "25.00e-3", "16.00", "-70.00", "400.0e3", "0").
pub fn eng(v: f64) -> String {
    eng_digits(v, 4)
}

/// [`eng`], with fewer significant figures where that is what it takes to fit `width`
/// characters (a truncated number would be a wrong number).
pub fn eng_fit(v: f64, width: usize) -> String {
    (1..=4)
        .rev()
        .map(|d| eng_digits(v, d))
        .find(|t| t.chars().count() <= width)
        .unwrap_or_else(|| format!("{v:.0e}"))
}

fn eng_digits(v: f64, digits: i32) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let mut exp3 = (v.abs().log10() / 3.0).floor() as i32 * 3;
    // 10^exp3 underflows to 0 below 1e-307 (a subnormal value showed as `infe-324`): scale
    // in two steps there.
    let mut mant = if exp3 < -300 {
        (v * 1e300) / 10f64.powi(exp3 + 300)
    } else {
        v / 10f64.powi(exp3)
    };
    let decimals = |m: f64| (digits - 1 - (m.abs().log10().floor() as i32).clamp(0, 2)).max(0);
    let mut text = format!("{:.*}", decimals(mant) as usize, mant);
    // Rounding may add an integer digit (99.999 → "100.00"): then one decimal fewer.
    if let Ok(r) = text.parse::<f64>()
        && decimals(r) < decimals(mant)
    {
        text = format!("{:.*}", decimals(r) as usize, r);
    }
    // Rounding to 4 figures may carry into the next power of 1000.
    if text.trim_start_matches('-').starts_with("1000") {
        exp3 += 3;
        mant /= 1000.0;
        text = format!("{:.*}", decimals(mant) as usize, mant);
    }
    if exp3 == 0 {
        text
    } else {
        format!("{text}e{exp3}")
    }
}

/// A frequency with 4 significant figures, plain notation ("8.649", "125.0", "1234").
pub fn freq(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

/// `text` broken into lines of at most `width` characters, at spaces where it can be (a word
/// longer than a line is split); at least one line.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let width = width.max(1);
    let mut lines = Vec::new();
    let mut line = String::new();
    let mut len = 0;
    for word in text.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let need = if len == 0 {
                word.len()
            } else {
                len + 1 + word.len()
            };
            if need <= width {
                if len > 0 {
                    line.push(' ');
                }
                line.extend(word.iter());
                len = need;
                break;
            }
            if len > 0 {
                lines.push(std::mem::take(&mut line));
                len = 0;
                continue;
            }
            // A word longer than a line: as much as fits, the rest on the next.
            let rest = word.split_off(width);
            line.extend(word.iter());
            lines.push(std::mem::take(&mut line));
            word = rest;
        }
    }
    if len > 0 || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// `3 s`, `5 min`, `2 h`, `4 days`.
pub fn short_duration(secs: u64) -> String {
    match secs {
        s if s < 90 => format!("{s} s"),
        s if s < 90 * 60 => format!("{} min", s / 60),
        s if s < 36 * 3600 => format!("{} h", s / 3600),
        s => format!("{} days", s / 86400),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engineering_keeps_four_figures() {
        assert_eq!(eng(8.0e9), "8.000e9");
        assert_eq!(eng(0.025), "25.00e-3");
        assert_eq!(eng(16.0), "16.00");
        assert_eq!(eng(-70.0), "-70.00");
        assert_eq!(eng(4.0e5), "400.0e3");
        assert_eq!(eng(999.96), "1.000e3");
        assert_eq!(eng(1.0), "1.000");
        assert_eq!(eng(0.0), "0");
        assert_eq!(eng(6.136e8), "613.6e6");
        assert_eq!(eng(-0.9408), "-940.8e-3");
        assert_eq!(eng_fit(-0.9408, 9), "-940.8e-3");
        assert_eq!(eng_fit(-1.2345e-12, 9), "-1.23e-12");
        assert_eq!(eng_fit(-1.2345e-12, 8), "-1.2e-12");
        assert_eq!(freq(8.648711), "8.649");
        assert_eq!(freq(125.0097), "125.0");
        assert_eq!(freq(2837.11), "2837");
    }

    #[test]
    fn engineering_notation_at_the_edges() {
        // Subnormals showed as `infe-324`; the rounding boundary gave five figures.
        assert_eq!(eng(4.9e-324), "4.941e-324");
        assert_eq!(eng(1e-310), "100.0e-312");
        assert_eq!(eng(9.9999e-5), "100.0e-6");
        assert_eq!(eng(-99.999e-6), "-100.0e-6");
        assert_eq!(eng(1e-300), "1.000e-300");
    }

    #[test]
    fn wrapping_keeps_every_character() {
        assert_eq!(wrap("", 10), vec![""]);
        assert_eq!(wrap("a bb ccc", 4), vec!["a bb", "ccc"]);
        assert_eq!(wrap("abcdefghij", 4), vec!["abcd", "efgh", "ij"]);
        let t = "refused: stations[1].x: x must not pass the next station's (got 0.6, the next is at 0.5)";
        for w in [10, 17, 40, 80] {
            let lines = wrap(t, w);
            assert!(lines.iter().all(|l| l.chars().count() <= w), "{lines:?}");
            assert_eq!(lines.concat().replace(' ', ""), t.replace(' ', ""));
            if w >= 17 {
                assert_eq!(lines.join(" "), t, "split only at spaces");
            }
        }
    }
}
