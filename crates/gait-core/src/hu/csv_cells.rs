//! Header and cell parsing shared by the CSV readers of [`crate::hu::kinematics_csv`] and
//! [`crate::schedule`] (moment tables): one header grammar, one number-cell check, one error
//! shape ([`GaitError::Parse`] naming file, 1-based line and column).
//!
//! Headers are `name`, `name_unit`, `name (unit)` or `name [unit]`, the name matched
//! case-insensitively against a table of known names (longest match for `name_unit`, so
//! `x_t_m` is `x_t` in `m`). A number cell must be present, non-empty, parse as `f64` and be
//! finite; the messages are `missing cell (row too short)`, `empty cell`,
//! `not a number: "x"` and `not finite: "inf"`.

use crate::{GaitError, Result};

/// [`GaitError::Parse`] at `file:line:column`.
pub(crate) fn parse_err(
    file: &str,
    line: usize,
    column: &str,
    reason: impl Into<String>,
) -> GaitError {
    GaitError::Parse {
        file: file.to_owned(),
        line,
        column: column.to_owned(),
        reason: reason.into(),
    }
}

/// A `csv` crate error (bad quoting, invalid UTF-8) at its line, no column.
pub(crate) fn csv_err(file: &str, e: &csv::Error) -> GaitError {
    #[allow(clippy::cast_possible_truncation)]
    let line = e.position().map_or(0, |p| p.line() as usize);
    parse_err(file, line, "", e.to_string())
}

/// The 1-based line a record (or header) starts on, `default` if the reader did not say.
pub(crate) fn record_line(rec: &csv::StringRecord, default: usize) -> usize {
    #[allow(clippy::cast_possible_truncation)]
    rec.position().map_or(default, |p| p.line() as usize)
}

/// (column, unit) of header `h` (module docs), `None` if it names no column of `names`.
pub(crate) fn split_header<'h, C: Copy>(
    h: &'h str,
    names: &[(&str, C)],
) -> Option<(C, Option<&'h str>)> {
    let lookup = |name: &str| {
        names
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name.trim()))
            .map(|(_, c)| *c)
    };
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let (Some(start), true) = (h.find(open), h.ends_with(close)) {
            let unit = h[start + open.len_utf8()..h.len() - close.len_utf8()].trim();
            return lookup(&h[..start]).map(|c| (c, Some(unit)));
        }
    }
    if let Some(c) = lookup(h) {
        return Some((c, None));
    }
    names
        .iter()
        .filter_map(|&(name, col)| {
            let head = h.get(..name.len())?;
            let unit = h.get(name.len()..)?.strip_prefix('_')?;
            head.eq_ignore_ascii_case(name)
                .then_some((name.len(), col, unit))
        })
        .max_by_key(|&(len, _, _)| len)
        .map(|(_, c, u)| (c, Some(u)))
}

/// The finite number in cell `k` of `rec` (module docs); errors name `headers[k]`.
pub(crate) fn number_cell(
    file: &str,
    line: usize,
    headers: &csv::StringRecord,
    rec: &csv::StringRecord,
    k: usize,
) -> Result<f64> {
    let name = &headers[k];
    let s = rec
        .get(k)
        .ok_or_else(|| parse_err(file, line, name, "missing cell (row too short)"))?;
    if s.is_empty() {
        return Err(parse_err(file, line, name, "empty cell"));
    }
    let v: f64 = s
        .parse()
        .map_err(|_| parse_err(file, line, name, format!("not a number: {s:?}")))?;
    if !v.is_finite() {
        return Err(parse_err(file, line, name, format!("not finite: {s:?}")));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: [(&str, u8); 3] = [("t", 0), ("x", 1), ("x_t", 2)];

    #[test]
    fn header_forms() {
        assert_eq!(split_header("T", &NAMES), Some((0, None)));
        assert_eq!(split_header("t (s)", &NAMES), Some((0, Some("s"))));
        assert_eq!(split_header("x_t [m]", &NAMES), Some((2, Some("m"))));
        assert_eq!(split_header("x_t_m", &NAMES), Some((2, Some("m"))));
        assert_eq!(split_header("x_mm", &NAMES), Some((1, Some("mm"))));
        assert_eq!(split_header("comment", &NAMES), None);
        assert_eq!(split_header("y (m)", &NAMES), None);
    }

    #[test]
    fn cell_messages() {
        let headers = csv::StringRecord::from(vec!["a", "b"]);
        let e = |row: Vec<&str>, k| {
            number_cell("f.csv", 3, &headers, &csv::StringRecord::from(row), k)
                .map_err(|e| e.to_string())
        };
        assert_eq!(e(vec!["1.5", "2"], 0), Ok(1.5));
        assert_eq!(
            e(vec!["1"], 1),
            Err("f.csv:3:b: missing cell (row too short)".into())
        );
        assert_eq!(e(vec!["", "1"], 0), Err("f.csv:3:a: empty cell".into()));
        assert_eq!(
            e(vec!["x", "1"], 0),
            Err("f.csv:3:a: not a number: \"x\"".into())
        );
        assert_eq!(
            e(vec!["inf", "1"], 0),
            Err("f.csv:3:a: not finite: \"inf\"".into())
        );
    }
}
