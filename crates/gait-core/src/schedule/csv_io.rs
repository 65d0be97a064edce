//! Reading and writing [`MomentTable`]s as CSV.
//!
//! The format is documented in the [`schedule`](super) module docs (section "CSV format").

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

use super::table::{Interpolation, MomentTable, TimeBase};
use crate::error::{GaitError, Result};
use crate::hu::csv_cells::{self, csv_err, number_cell as cell, parse_err, record_line};
use crate::onyshko_winter::{MOMENT_NAMES, N_MOMENTS};

/// What a header cell names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Column {
    Seconds,
    Percent,
    Moment(usize),
    Extra,
}

/// Known base names and their column.
fn known_columns() -> [(&'static str, Column); 2 + N_MOMENTS] {
    let mut names = [("t", Column::Seconds); 2 + N_MOMENTS];
    names[1] = ("percent", Column::Percent);
    for (j, n) in MOMENT_NAMES.iter().enumerate() {
        names[2 + j] = (n, Column::Moment(j));
    }
    names
}

/// Splits a header into (column, unit): `name`, `name_unit`, `name (unit)`, `name [unit]`.
fn split_header(h: &str) -> (Column, Option<&str>) {
    csv_cells::split_header(h, &known_columns()).unwrap_or((Column::Extra, None))
}

/// `N·m` → `Nm`: drops spaces and the product signs `· ⋅ * .`.
fn normalize_unit(u: &str) -> String {
    u.chars()
        .filter(|c| !matches!(c, ' ' | '·' | '⋅' | '*' | '.' | '•' | '\u{a0}'))
        .collect()
}

fn unit_ok(col: Column, unit: &str) -> bool {
    let u = normalize_unit(unit);
    match col {
        Column::Seconds => u == "s",
        Column::Percent => u == "%",
        Column::Moment(_) => u == "Nm",
        Column::Extra => true,
    }
}

fn expected_unit(col: Column) -> &'static str {
    match col {
        Column::Seconds => "s",
        Column::Percent => "%",
        Column::Moment(_) | Column::Extra => "N·m (also Nm, N m, N*m)",
    }
}

/// Where the known columns are in the header.
struct Layout {
    time: (usize, Column),
    moments: [usize; N_MOMENTS],
}

fn layout(file: &str, line: usize, headers: &csv::StringRecord) -> Result<Layout> {
    let mut time: Option<(usize, Column)> = None;
    let mut moments: [Option<usize>; N_MOMENTS] = [None; N_MOMENTS];
    for (k, h) in headers.iter().enumerate() {
        let (col, unit) = split_header(h);
        if col == Column::Extra {
            continue;
        }
        if let Some(u) = unit {
            if !unit_ok(col, u) {
                return Err(parse_err(
                    file,
                    line,
                    h,
                    format!("unknown unit `{u}`; expected {}", expected_unit(col)),
                ));
            }
        }
        let earlier = match col {
            Column::Seconds | Column::Percent => time.replace((k, col)).map(|(i, _)| i),
            Column::Moment(j) => moments[j].replace(k),
            Column::Extra => None,
        };
        if let Some(i) = earlier {
            let reason = format!(
                "duplicate column (column {} `{}` already gives {})",
                i + 1,
                &headers[i],
                if matches!(col, Column::Moment(_)) {
                    "this moment"
                } else {
                    "the time"
                }
            );
            return Err(parse_err(file, line, h, reason));
        }
    }
    let time = time.ok_or_else(|| {
        parse_err(
            file,
            line,
            "t",
            "missing time column: need `t` (s) or `percent` (% of step)",
        )
    })?;
    let mut found = [0; N_MOMENTS];
    for (j, m) in moments.iter().enumerate() {
        found[j] = m.ok_or_else(|| parse_err(file, line, MOMENT_NAMES[j], "missing column"))?;
    }
    Ok(Layout {
        time,
        moments: found,
    })
}

impl MomentTable {
    /// Reads a table from a CSV file (format: [CSV format](super#csv-format)); errors name
    /// `path`. `step_time` (s) is the nominal step duration, required when the file has a
    /// `percent` column and ignored when it has a `t` column.
    pub fn from_csv_path(
        path: impl AsRef<Path>,
        interpolation: Interpolation,
        step_time: Option<f64>,
    ) -> Result<Self> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let file = File::open(path).map_err(|source| GaitError::Io {
            path: label.clone(),
            source,
        })?;
        Self::from_csv_reader(BufReader::new(file), &label, interpolation, step_time)
    }

    /// Reads a table from CSV text; `file_label` is the file name used in errors (e.g.
    /// `"<string>"`). See [`MomentTable::from_csv_path`].
    ///
    /// ```
    /// use gait_core::schedule::{Interpolation, MomentTable};
    /// let csv = "t (s),M_ra,M_rk,M_rh,M_lh,M_lk,M_la (N·m)\n0,0,0,0,0,0,0\n1,1,2,3,4,5,6\n";
    /// let t = MomentTable::from_csv_reader(csv.as_bytes(), "walk.csv", Interpolation::Linear, None)?;
    /// assert_eq!(t.at_time(0.5)[5], 3.0);
    ///
    /// let bad = "t (ms),M_ra,M_rk,M_rh,M_lh,M_lk,M_la\n0,0,0,0,0,0,0\n1,1,2,3,4,5,6\n";
    /// let e = MomentTable::from_csv_reader(bad.as_bytes(), "walk.csv", Interpolation::Linear, None);
    /// assert!(e.unwrap_err().to_string().starts_with("walk.csv:1:t (ms): unknown unit"));
    /// # Ok::<(), gait_core::GaitError>(())
    /// ```
    pub fn from_csv_reader<R: Read>(
        reader: R,
        file_label: &str,
        interpolation: Interpolation,
        step_time: Option<f64>,
    ) -> Result<Self> {
        let file = file_label;
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(reader);
        let headers = rdr.headers().map_err(|e| csv_err(file, &e))?.clone();
        let header_line = record_line(&headers, 1);
        let lay = layout(file, header_line, &headers)?;
        let (tk, tcol) = lay.time;
        let time_base = match (tcol, step_time) {
            (Column::Percent, Some(step_time)) => TimeBase::Percent { step_time },
            (Column::Percent, None) => {
                return Err(parse_err(
                    file,
                    header_line,
                    &headers[tk],
                    "a `percent` time column needs the nominal step duration `step_time` (s)",
                ))
            }
            _ => TimeBase::Seconds,
        };

        let mut time = Vec::new();
        let mut rows = Vec::new();
        let mut prev: Option<(f64, usize)> = None;
        let mut last_line = header_line;
        for rec in rdr.records() {
            let rec = rec.map_err(|e| csv_err(file, &e))?;
            let line = record_line(&rec, 0);
            last_line = line;
            let t = cell(file, line, &headers, &rec, tk)?;
            if let Some((tp, lp)) = prev {
                if t == tp {
                    return Err(parse_err(
                        file,
                        line,
                        &headers[tk],
                        format!("duplicate time {t} (also on line {lp})"),
                    ));
                }
                if t < tp {
                    return Err(parse_err(
                        file,
                        line,
                        &headers[tk],
                        format!("time {t} is before {tp} on line {lp}; times must increase"),
                    ));
                }
            }
            prev = Some((t, line));
            let mut row = [0.0; N_MOMENTS];
            for (j, &k) in lay.moments.iter().enumerate() {
                row[j] = cell(file, line, &headers, &rec, k)?;
            }
            time.push(t);
            rows.push(row);
        }
        if time.len() < interpolation.min_rows() {
            return Err(parse_err(
                file,
                last_line,
                &headers[tk],
                format!(
                    "{} data rows; {} interpolation needs at least {}",
                    time.len(),
                    match interpolation {
                        Interpolation::Linear => "linear",
                        Interpolation::CubicSpline => "cubic-spline",
                    },
                    interpolation.min_rows()
                ),
            ));
        }
        MomentTable::new(time_base, interpolation, time, rows)
    }

    /// Writes the table as CSV with unit-carrying headers (`t_s` or `percent_%`, then
    /// `M_ra_Nm` … `M_la_Nm`), values in Rust's shortest round-trip form. A percent table's
    /// `step_time` is not stored in the file.
    pub fn to_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let io_err = |source| GaitError::Io {
            path: path.display().to_string(),
            source,
        };
        let file = File::create(path).map_err(io_err)?;
        let mut w = BufWriter::new(file);
        self.to_csv_writer(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)
    }

    /// Writes the CSV text of [`MomentTable::to_csv`] to any writer.
    pub fn to_csv_writer<W: Write>(&self, writer: W) -> std::io::Result<()> {
        let mut w = csv::Writer::from_writer(writer);
        let time_header = match self.time_base() {
            TimeBase::Seconds => "t_s",
            TimeBase::Percent { .. } => "percent_%",
        };
        let mut header = vec![time_header.to_owned()];
        header.extend(MOMENT_NAMES.iter().map(|n| format!("{n}_Nm")));
        w.write_record(&header)?;
        for (x, row) in self.knots().iter().zip(self.rows()) {
            let mut rec = vec![x.to_string()];
            rec.extend(row.iter().map(f64::to_string));
            w.write_record(&rec)?;
        }
        w.flush()
    }
}
