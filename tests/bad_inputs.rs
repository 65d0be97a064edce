//! The bad-input corpus `tests/bad_inputs/`: every entry of `expected.toml` is run through
//! its entry point and must fail with the listed error kind, field name, `line:column` and
//! message fragments — never panic, never succeed.
//!
//! | manifest table | entry point |
//! |---|---|
//! | `[[params]]` | `Params::load(file)`, and `from_json_str` / `from_toml_str` on its text |
//! | `[[csv]]` | `MomentTable::from_csv_path(file, ..)` and `from_csv_reader(bytes, label, ..)` |
//! | `[[perturbation]]` | `input.parse::<Perturbation>()` |
//! | `[[options]]` | `serde_json` → `SimOptions`, then `simulate(synthetic_step)` |
//! | `[[initial]]` | `synthetic_step()`'s start with one field replaced, then `simulate` |
//!
//! The root package has no `toml` dev-dependency, so the manifest is read by the small
//! parser at the bottom (the TOML subset the manifest uses: `[[table]]` headers, `key = value`
//! with strings, integers, floats incl. `nan`/`inf`, booleans and one-line arrays). The
//! Python test reads the same file with `tomllib`, which checks that it is real TOML.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gaitdyn::onyshko_winter::Params;
use gaitdyn::schedule::{Interpolation, MomentTable, Perturbation};
use gaitdyn::simulate::{fixtures::synthetic_step, simulate, Recording, SimOptions};
use gaitdyn::GaitError;

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

/// One manifest entry: its table name and keys.
#[derive(Debug)]
struct Entry {
    table: String,
    keys: BTreeMap<String, Value>,
}

impl Entry {
    fn str(&self, key: &str) -> Option<&str> {
        match self.keys.get(key) {
            Some(Value::Str(s)) => Some(s),
            Some(other) => panic!("{self:?}: `{key}` must be a string, got {other:?}"),
            None => None,
        }
    }
    fn req(&self, key: &str) -> &str {
        self.str(key)
            .unwrap_or_else(|| panic!("{self:?}: missing `{key}`"))
    }
    fn float(&self, key: &str) -> Option<f64> {
        match self.keys.get(key) {
            Some(Value::Float(v)) => Some(*v),
            Some(Value::Int(v)) => Some(*v as f64),
            Some(other) => panic!("{self:?}: `{key}` must be a number, got {other:?}"),
            None => None,
        }
    }
    fn int(&self, key: &str) -> Option<i64> {
        match self.keys.get(key) {
            Some(Value::Int(v)) => Some(*v),
            Some(other) => panic!("{self:?}: `{key}` must be an integer, got {other:?}"),
            None => None,
        }
    }
    fn fragments(&self) -> Vec<&str> {
        match self.keys.get("contains") {
            Some(Value::Array(items)) => items
                .iter()
                .map(|v| match v {
                    Value::Str(s) => s.as_str(),
                    other => panic!("{self:?}: `contains` items must be strings, got {other:?}"),
                })
                .collect(),
            Some(other) => panic!("{self:?}: `contains` must be an array, got {other:?}"),
            None => Vec::new(),
        }
    }
    fn label(&self) -> String {
        let what = self
            .str("file")
            .or_else(|| self.str("input"))
            .or_else(|| self.str("case"))
            .unwrap_or("?");
        format!("[[{}]] {what}", self.table)
    }
}

fn kind_of(e: &GaitError) -> &'static str {
    match e {
        GaitError::InvalidParameter { .. } => "InvalidParameter",
        GaitError::InvalidArgument { .. } => "InvalidArgument",
        GaitError::SingularMassMatrix { .. } => "SingularMassMatrix",
        GaitError::Parse { .. } => "Parse",
        GaitError::Io { .. } => "Io",
        GaitError::Aborted { .. } => "Aborted",
    }
}

/// Checks `err` against the entry: kind, `name` (InvalidParameter/InvalidArgument),
/// `line`/`column` (Parse), `file_label` (the label the error must carry), fragments.
fn check(entry: &Entry, via: &str, err: &GaitError, file_label: Option<&str>) -> Vec<String> {
    let mut failures = Vec::new();
    let msg = err.to_string();
    let mut fail = |what: String| {
        failures.push(format!(
            "{} via {via}: {what}\n    got: {msg}",
            entry.label()
        ))
    };
    let kind = entry.req("kind");
    if kind_of(err) != kind {
        fail(format!("kind {} (expected {kind})", kind_of(err)));
    }
    match err {
        GaitError::InvalidParameter { name, .. } | GaitError::InvalidArgument { name, .. } => {
            if let Some(want) = entry.str("name") {
                if name != want {
                    fail(format!("name `{name}` (expected `{want}`)"));
                }
            }
        }
        GaitError::Parse {
            file, line, column, ..
        } => {
            if let Some(want) = entry.int("line") {
                if *line as i64 != want {
                    fail(format!("line {line} (expected {want})"));
                }
            }
            if let Some(want) = entry.str("column") {
                if column != want {
                    fail(format!("column `{column}` (expected `{want}`)"));
                }
            }
            if let Some(want) = file_label {
                if file != want {
                    fail(format!("file `{file}` (expected `{want}`)"));
                }
            }
        }
        GaitError::Io { path, .. } => {
            if let Some(want) = file_label {
                if path != want {
                    fail(format!("path `{path}` (expected `{want}`)"));
                }
            }
        }
        GaitError::SingularMassMatrix { .. } | GaitError::Aborted { .. } => {}
    }
    for fragment in entry.fragments() {
        if !msg.contains(fragment) {
            fail(format!("message lacks {fragment:?}"));
        }
    }
    if std::env::var_os("GAITDYN_PRINT_ERRORS").is_some() {
        eprintln!("{} via {via}: {msg}", entry.label());
    }
    failures
}

fn run_params(entry: &Entry) -> Vec<String> {
    let rel = entry.req("file");
    let path = corpus_dir().join(rel);
    let mut failures = Vec::new();
    match Params::load(&path) {
        Ok(p) => failures.push(format!("{}: Params::load succeeded: {p:?}", entry.label())),
        Err(e) => {
            let label = path.display().to_string();
            failures.extend(check(entry, "Params::load", &e, Some(&label)));
        }
    }
    // The text parsers give the same error with their own label (skipped for a missing file).
    if entry.req("kind") != "Io" {
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
        let (via, label, result) = if rel.ends_with(".toml") {
            (
                "Params::from_toml_str",
                "<toml>",
                Params::from_toml_str(&text),
            )
        } else {
            (
                "Params::from_json_str",
                "<json>",
                Params::from_json_str(&text),
            )
        };
        match result {
            Ok(p) => failures.push(format!("{}: {via} succeeded: {p:?}", entry.label())),
            Err(e) => failures.extend(check(entry, via, &e, Some(label))),
        }
    }
    failures
}

fn interpolation(entry: &Entry) -> Interpolation {
    match entry.str("interpolation").unwrap_or("linear") {
        "linear" => Interpolation::Linear,
        "cubic" | "cubic_spline" => Interpolation::CubicSpline,
        other => panic!("{}: unknown interpolation {other}", entry.label()),
    }
}

fn run_csv(entry: &Entry) -> Vec<String> {
    let rel = entry.req("file");
    let path = corpus_dir().join(rel);
    let interp = interpolation(entry);
    let step_time = entry.float("step_time");
    let mut failures = Vec::new();
    let label = path.display().to_string();
    match MomentTable::from_csv_path(&path, interp, step_time) {
        Ok(t) => failures.push(format!("{}: from_csv_path succeeded: {t:?}", entry.label())),
        Err(e) => failures.extend(check(entry, "from_csv_path", &e, Some(&label))),
    }
    if entry.req("kind") != "Io" {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
        match MomentTable::from_csv_reader(bytes.as_slice(), "<bytes>", interp, step_time) {
            Ok(t) => failures.push(format!(
                "{}: from_csv_reader succeeded: {t:?}",
                entry.label()
            )),
            Err(e) => failures.extend(check(entry, "from_csv_reader", &e, Some("<bytes>"))),
        }
    }
    failures
}

fn run_perturbation(entry: &Entry) -> Vec<String> {
    match entry.req("input").parse::<Perturbation>() {
        Ok(p) => vec![format!("{}: parsed as {p:?}", entry.label())],
        Err(e) => check(entry, "parse::<Perturbation>", &e, None),
    }
}

/// Short, unrecorded runs: an option error must come before any integration.
fn quick(mut o: SimOptions) -> SimOptions {
    o.recording = match o.recording {
        Recording::Interval { dt } if dt > 0.0 => Recording::None,
        r => r,
    };
    o
}

fn run_options(entry: &Entry) -> Vec<String> {
    let rel = entry.req("file");
    let text =
        std::fs::read_to_string(corpus_dir().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
    let options: SimOptions = match serde_json::from_str(&text) {
        Ok(o) => o,
        Err(e) => {
            // Rejected by serde before it becomes a SimOptions: no GaitError to check.
            let msg = e.to_string();
            if entry.req("kind") != "Deserialize" {
                return vec![format!("{}: serde_json rejected it: {msg}", entry.label())];
            }
            let missing: Vec<_> = entry
                .fragments()
                .into_iter()
                .filter(|f| !msg.contains(f))
                .map(|f| format!("{}: message lacks {f:?}\n    got: {msg}", entry.label()))
                .collect();
            return missing;
        }
    };
    let mut failures = Vec::new();
    match options.validate() {
        Ok(()) => failures.push(format!("{}: SimOptions::validate passed", entry.label())),
        Err(e) => failures.extend(check(entry, "SimOptions::validate", &e, None)),
    }
    let (model, schedule, start) = synthetic_step();
    match simulate(&model, &schedule, &start, &quick(options)) {
        Ok(r) => failures.push(format!(
            "{}: simulate ran ({})",
            entry.label(),
            r.summary.status.name()
        )),
        Err(e) => failures.extend(check(entry, "simulate", &e, None)),
    }
    failures
}

fn run_initial(entry: &Entry) -> Vec<String> {
    let (model, schedule, mut start) = synthetic_step();
    let value = entry
        .float("value")
        .unwrap_or_else(|| panic!("{}: missing `value`", entry.label()));
    let index = entry
        .int("index")
        .map(|i| usize::try_from(i).unwrap_or(usize::MAX));
    match (entry.req("field"), index) {
        ("theta", Some(i)) => start.theta[i] = value,
        ("omega", Some(i)) => start.omega[i] = value,
        ("S", None) => start.s = value,
        ("t0", None) => start.t0 = value,
        (f, i) => panic!("{}: unknown field {f} / index {i:?}", entry.label()),
    }
    let mut failures = Vec::new();
    match start.validate() {
        Ok(()) => failures.push(format!("{}: InitialState::validate passed", entry.label())),
        Err(e) => failures.extend(check(entry, "InitialState::validate", &e, None)),
    }
    let options = SimOptions {
        t_max: 0.3,
        recording: Recording::None,
        ..SimOptions::default()
    };
    match simulate(&model, &schedule, &start, &options) {
        Ok(r) => failures.push(format!(
            "{}: simulate ran ({})",
            entry.label(),
            r.summary.status.name()
        )),
        Err(e) => failures.extend(check(entry, "simulate", &e, None)),
    }
    failures
}

fn manifest() -> Vec<Entry> {
    let path = corpus_dir().join("expected.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    mini_toml::parse(&text).unwrap_or_else(|e| panic!("expected.toml: {e}"))
}

#[test]
fn every_manifest_entry_fails_as_expected() {
    let entries = manifest();
    let mut failures = Vec::new();
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for entry in &entries {
        let f = match entry.table.as_str() {
            "params" => run_params(entry),
            "csv" => run_csv(entry),
            "perturbation" => run_perturbation(entry),
            "options" => run_options(entry),
            "initial" => run_initial(entry),
            other => panic!("expected.toml: unknown table [[{other}]]"),
        };
        *counts
            .entry(match entry.table.as_str() {
                "params" => "params",
                "csv" => "csv",
                "perturbation" => "perturbation",
                "options" => "options",
                _ => "initial",
            })
            .or_default() += 1;
        failures.extend(f);
    }
    eprintln!("bad inputs checked: {counts:?}");
    assert!(
        failures.is_empty(),
        "{} of {} entries misbehaved:\n{}",
        failures.len(),
        entries.len(),
        failures.join("\n")
    );
    for (table, min) in [
        ("params", 10),
        ("csv", 10),
        ("perturbation", 8),
        ("options", 6),
        ("initial", 3),
    ] {
        assert!(
            counts.get(table).copied().unwrap_or(0) >= min,
            "too few [[{table}]] entries: {counts:?}"
        );
    }
}

/// Every corpus file is listed in the manifest (or is a `valid_*` control), so no bad input
/// sits there untested.
#[test]
fn every_corpus_file_is_in_the_manifest() {
    let listed: Vec<String> = manifest()
        .iter()
        .filter_map(|e| e.str("file").map(str::to_owned))
        .collect();
    let mut unlisted = Vec::new();
    for sub in ["params", "csv", "options"] {
        let dir = corpus_dir().join(sub);
        for f in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let name = f
                .map(|f| f.file_name().to_string_lossy().into_owned())
                .unwrap_or_default();
            let rel = format!("{sub}/{name}");
            if !name.starts_with("valid") && !listed.contains(&rel) {
                unlisted.push(rel);
            }
        }
    }
    assert!(
        unlisted.is_empty(),
        "corpus files missing from expected.toml: {unlisted:?}"
    );
}

/// The controls: the same formats, well formed, are accepted (so the failures above are
/// caused by the one defect each file carries).
#[test]
fn valid_controls_are_accepted() {
    let dir = corpus_dir();
    let json = Params::load(dir.join("params/valid_table_a1.json")).unwrap();
    let toml = Params::load(dir.join("params/valid_table_a1.toml")).unwrap();
    assert_eq!(json, Params::table_a1());
    assert_eq!(toml, Params::table_a1());
    let t = MomentTable::from_csv_path(dir.join("csv/valid.csv"), Interpolation::CubicSpline, None)
        .unwrap();
    assert_eq!(t.len(), 4);
    let p = MomentTable::from_csv_path(
        dir.join("csv/percent.csv"),
        Interpolation::Linear,
        Some(0.55),
    )
    .unwrap();
    assert_eq!(p.time_range(), (0.0, 0.55));
    for ok in [
        "left_ankle:phase1:+20%",
        "M_la:p1:*1.2",
        "right-knee:t0.1-0.2:+5Nm",
        "3:always:-10%",
        "la:t1e-3-2e-1s:-2 N·m",
    ] {
        ok.parse::<Perturbation>()
            .unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
    let (model, schedule, start) = synthetic_step();
    let o = SimOptions {
        t_max: 0.3,
        recording: Recording::None,
        ..SimOptions::default()
    };
    assert_eq!(
        simulate(&model, &schedule, &start, &o)
            .unwrap()
            .summary
            .status
            .name(),
        "completed"
    );
}

#[derive(Clone, Debug, PartialEq)]
enum Value {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Array(Vec<Value>),
}

/// The TOML subset of `expected.toml` (see the module docs). Errors name the line.
mod mini_toml {
    use super::{Entry, Value};

    pub(super) fn parse(text: &str) -> Result<Vec<Entry>, String> {
        let mut entries: Vec<Entry> = Vec::new();
        for (n, raw) in text.lines().enumerate() {
            let at = |e: String| format!("line {}: {e}", n + 1);
            let line = strip_comment(raw).trim();
            if line.is_empty() {
                continue;
            }
            if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
                entries.push(Entry {
                    table: name.trim().to_owned(),
                    keys: Default::default(),
                });
                continue;
            }
            let (key, value) = line
                .split_once('=')
                .ok_or_else(|| at(format!("expected key = value: {raw}")))?;
            let key = key.trim().to_owned();
            let (value, rest) = parse_value(value.trim()).map_err(at)?;
            if !rest.trim().is_empty() {
                return Err(at(format!("trailing text {rest:?}")));
            }
            let entry = entries
                .last_mut()
                .ok_or_else(|| at("key outside a [[table]]".into()))?;
            if entry.keys.insert(key.clone(), value).is_some() {
                return Err(at(format!("duplicate key {key}")));
            }
        }
        Ok(entries)
    }

    /// Drops a `#` comment that is not inside a string.
    fn strip_comment(line: &str) -> &str {
        let mut quote: Option<char> = None;
        let mut escaped = false;
        for (i, c) in line.char_indices() {
            match quote {
                Some('"') if escaped => escaped = false,
                Some('"') if c == '\\' => escaped = true,
                Some(q) if c == q => quote = None,
                Some(_) => {}
                None if c == '"' || c == '\'' => quote = Some(c),
                None if c == '#' => return &line[..i],
                None => {}
            }
        }
        line
    }

    /// One value at the start of `s`; returns it and the rest.
    fn parse_value(s: &str) -> Result<(Value, &str), String> {
        if let Some(body) = s.strip_prefix('"') {
            let mut out = String::new();
            let mut chars = body.char_indices();
            while let Some((i, c)) = chars.next() {
                match c {
                    '"' => return Ok((Value::Str(out), &body[i + 1..])),
                    '\\' => match chars.next().map(|(_, e)| e) {
                        Some('"') => out.push('"'),
                        Some('\\') => out.push('\\'),
                        Some('n') => out.push('\n'),
                        Some('t') => out.push('\t'),
                        Some('u') => {
                            let hex: String = (0..4)
                                .filter_map(|_| chars.next().map(|(_, h)| h))
                                .collect();
                            let c = u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32);
                            out.push(c.ok_or_else(|| format!("bad \\u{hex}"))?);
                        }
                        other => return Err(format!("unsupported escape \\{other:?}")),
                    },
                    c => out.push(c),
                }
            }
            return Err("unterminated string".into());
        }
        if let Some(body) = s.strip_prefix('\'') {
            let end = body.find('\'').ok_or("unterminated literal string")?;
            return Ok((Value::Str(body[..end].to_owned()), &body[end + 1..]));
        }
        if let Some(mut rest) = s.strip_prefix('[') {
            let mut items = Vec::new();
            loop {
                rest = rest.trim_start();
                if let Some(r) = rest.strip_prefix(']') {
                    return Ok((Value::Array(items), r));
                }
                let (v, r) = parse_value(rest)?;
                items.push(v);
                rest = r.trim_start();
                rest = rest.strip_prefix(',').unwrap_or(rest);
            }
        }
        let end = s.find([',', ']']).unwrap_or(s.len());
        let (word, rest) = (s[..end].trim(), &s[end..]);
        let value = match word {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            "nan" | "+nan" | "-nan" => Value::Float(f64::NAN),
            "inf" | "+inf" => Value::Float(f64::INFINITY),
            "-inf" => Value::Float(f64::NEG_INFINITY),
            w => {
                let w = w.replace('_', "");
                if let Ok(i) = w.parse::<i64>() {
                    Value::Int(i)
                } else {
                    Value::Float(
                        w.parse::<f64>()
                            .map_err(|_| format!("bad value {word:?}"))?,
                    )
                }
            }
        };
        Ok((value, rest))
    }
}
