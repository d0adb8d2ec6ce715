//! Small range checks shared by the vehicle and mission validation passes. Each failure
//! is an [`Issue`]: the dotted key path and a message that quotes the valid range and the
//! value found. The loader adds the file name and the line and column.

/// One validation failure, before the file and location are attached.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Issue {
    /// Dotted key path, e.g. `target.eccentricity` or `segments[1].mass_flow_kg_s`.
    pub field: String,
    pub message: String,
}

pub(crate) type Checked<T> = Result<T, Issue>;

pub(crate) fn issue(field: impl Into<String>, message: impl Into<String>) -> Issue {
    Issue {
        field: field.into(),
        message: message.into(),
    }
}

/// `prefix.key`, or `key` when the prefix is empty.
pub(crate) fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// A number as a user reads it: plain decimals for ordinary magnitudes, scientific
/// notation for huge or tiny ones (`1e300`, not three hundred digits).
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// A finite number.
pub(crate) fn finite(field: &str, v: f64) -> Checked<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        let v = num(v);
        Err(issue(field, format!("expected a finite number, got {v}")))
    }
}

/// A finite number > 0.
pub(crate) fn positive(field: &str, v: f64, unit: &str) -> Checked<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        let v = num(v);
        Err(issue(
            field,
            format!("expected a finite value > 0{}, got {v}", unit_suffix(unit)),
        ))
    }
}

/// A finite number >= 0.
pub(crate) fn non_negative(field: &str, v: f64, unit: &str) -> Checked<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        let v = num(v);
        Err(issue(
            field,
            format!("expected a finite value >= 0{}, got {v}", unit_suffix(unit)),
        ))
    }
}

/// lo <= v <= hi.
pub(crate) fn closed(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Checked<f64> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        let v = num(v);
        Err(issue(
            field,
            format!(
                "expected a value in [{}, {}]{}, got {v}",
                num(lo),
                num(hi),
                unit_suffix(unit)
            ),
        ))
    }
}

/// An integer count in [lo, hi].
pub(crate) fn count(field: &str, v: usize, lo: usize, hi: usize) -> Checked<usize> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(issue(
            field,
            format!("expected an integer in [{lo}, {hi}], got {v}"),
        ))
    }
}

/// A tolerance in (0, `max`]: above `max` a converged answer no longer means anything
/// (each bound is measured; see the constants in [`super::plausible`]).
pub(crate) fn tolerance(field: &str, v: f64, max: f64) -> Checked<f64> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(v)
    } else {
        let v = num(v);
        Err(issue(
            field,
            format!("expected a tolerance in (0, {max:e}], got {v}"),
        ))
    }
}

/// lo < v <= hi.
pub(crate) fn above_upto(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Checked<f64> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(v)
    } else {
        let v = num(v);
        Err(issue(
            field,
            format!(
                "expected a value in ({}, {}]{}, got {v}",
                num(lo),
                num(hi),
                unit_suffix(unit)
            ),
        ))
    }
}

/// A TOML array that must hold exactly `n` numbers (a position or velocity vector).
pub(crate) fn vector<const N: usize>(field: &str, v: &[f64]) -> Checked<[f64; N]> {
    if v.len() != N {
        return Err(issue(
            field,
            format!("expected an array of {N} numbers, got {} entries", v.len()),
        ));
    }
    let mut out = [0.0; N];
    for (k, (slot, &x)) in out.iter_mut().zip(v).enumerate() {
        *slot = finite(&format!("{field}[{k}]"), x)?;
    }
    Ok(out)
}

/// Every entry of a table column within [lo, hi].
pub(crate) fn column_within(field: &str, col: &[f64], lo: f64, hi: f64, unit: &str) -> Checked<()> {
    for (k, &v) in col.iter().enumerate() {
        closed(&format!("{field}[{k}]"), v, lo, hi, unit)?;
    }
    Ok(())
}

/// A table: a strictly increasing abscissa `x` (at least `min_len` points, all finite) and
/// columns of the same length, all finite.
pub(crate) fn table(
    prefix: &str,
    x_key: &str,
    x: &[f64],
    min_len: usize,
    columns: &[(&str, &[f64])],
) -> Checked<()> {
    let x_field = join(prefix, x_key);
    if x.len() < min_len {
        return Err(issue(
            &x_field,
            format!("expected at least {min_len} point(s), got {}", x.len()),
        ));
    }
    for (k, &v) in x.iter().enumerate() {
        finite(&format!("{x_field}[{k}]"), v)?;
        if k > 0 && v <= x[k - 1] {
            return Err(issue(
                format!("{x_field}[{k}]"),
                format!(
                    "{x_key} must be strictly increasing; entry {k} is {v} after {}",
                    x[k - 1]
                ),
            ));
        }
    }
    for (key, col) in columns {
        let field = join(prefix, key);
        if col.len() != x.len() {
            return Err(issue(
                &field,
                format!(
                    "expected {} entries to match {x_key} ({} entries), got {}",
                    x.len(),
                    x.len(),
                    col.len()
                ),
            ));
        }
        for (k, &v) in col.iter().enumerate() {
            finite(&format!("{field}[{k}]"), v)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_quote_bounds_and_value() {
        let e = positive("a.b", -1.0, "N").unwrap_err();
        assert_eq!(e.field, "a.b");
        assert_eq!(e.message, "expected a finite value > 0 N, got -1");
        assert!(positive("a", f64::INFINITY, "").is_err());
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(285.2), "285.2");
        assert_eq!(
            closed("a", 1e308, 0.0, 1.0, "km").unwrap_err().message,
            "expected a value in [0, 1] km, got 1e308"
        );
        assert!(non_negative("a", 0.0, "kg").is_ok());
        assert!(closed("a", f64::NAN, 0.0, 1.0, "").is_err());
        assert!(tolerance("t", 1.0, 1e-3).is_err());
        assert!(tolerance("t", 1e-3, 1e-3).is_ok());
        assert_eq!(
            tolerance("t", 0.5, 1e-3).unwrap_err().message,
            "expected a tolerance in (0, 1e-3], got 0.5"
        );
        assert!(vector::<3>("p", &[1.0, 2.0, 3.0, 4.0]).is_err());
        assert!(vector::<3>("p", &[1.0, 2.0]).is_err());
        assert_eq!(vector::<3>("p", &[1.0, 2.0, 3.0]).unwrap(), [1.0, 2.0, 3.0]);
        assert_eq!(
            count("n", 0, 1, 5).unwrap_err().message,
            "expected an integer in [1, 5], got 0"
        );
    }

    #[test]
    fn tables_need_increasing_abscissa_and_equal_lengths() {
        let x = [0.0, 1.0, 1.0];
        let e = table("w", "altitude_m", &x, 1, &[]).unwrap_err();
        assert_eq!(e.field, "w.altitude_m[2]");
        let e = table("w", "altitude_m", &[0.0, 1.0], 1, &[("east_mps", &[1.0])]).unwrap_err();
        assert_eq!(e.field, "w.east_mps");
        assert!(e.message.contains("expected 2 entries"));
        assert!(table("w", "altitude_m", &[0.0, 1.0], 2, &[("e", &[1.0, 2.0])]).is_ok());
    }
}
