//! Reading mission and vehicle files: parse the TOML with spans, apply `--set`
//! overrides, deserialise into the raw mirror ([`super::raw`]), validate into domain
//! types, and turn every failure into one [`InputError`] naming the file, the line and
//! column (when the value came from the file), the dotted key path and what is expected.

use super::checks::Issue;
use super::overrides::{self, Override, SET_SPAN};
use super::raw::{RawGuessFile, RawMission, RawVehicle};
use super::robustness::validate_robustness;
use super::validate::validate_mission;
use super::vehicle_file::validate_vehicle;
use super::InputError;
use super::{Mission, RobustnessGuess};
use crate::model::vehicle::Vehicle;
use serde::de::DeserializeOwned;
use std::path::Path;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Read, override, check and resolve a mission file and its vehicle file.
///
/// `overrides` are `key.path=value` strings (`--set`); `vehicle.<path>=value` changes the
/// vehicle file's keys. The vehicle file is found relative to the mission file.
pub fn load_mission(path: &Path, overrides: &[String]) -> Result<Mission, InputError> {
    let parsed = overrides
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let (vehicle_set, mission_set): (Vec<Override>, Vec<Override>) = parsed
        .into_iter()
        .partition(|o| o.path.len() > 1 && o.path[0] == "vehicle");
    let vehicle_set: Vec<Override> = vehicle_set
        .into_iter()
        .map(|o| Override {
            path: o.path[1..].to_vec(),
            ..o
        })
        .collect();

    let text = read(path, None)?;
    let doc = Doc::parse(path, &text, &mission_set)?;
    let raw: RawMission = doc.deserialize()?;
    let vehicle_path = path.parent().unwrap_or(Path::new("")).join(&raw.vehicle);
    let vehicle_text = read(&vehicle_path, Some(&doc))?;
    let vehicle_doc = Doc::parse(&vehicle_path, &vehicle_text, &vehicle_set)?;
    let raw_vehicle: RawVehicle = vehicle_doc.deserialize()?;
    let vehicle_dir = vehicle_path.parent().unwrap_or(Path::new(""));
    let vehicle = validate_vehicle(&raw_vehicle, vehicle_dir).map_err(|i| vehicle_doc.error(i))?;
    validate_mission(&raw, vehicle, path).map_err(|i| doc.error(i))
}

/// Read, override, check and resolve a vehicle file on its own.
pub fn load_vehicle(path: &Path, overrides: &[String]) -> Result<Vehicle, InputError> {
    let parsed = overrides
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    let text = read(path, None)?;
    let doc = Doc::parse(path, &text, &parsed)?;
    let raw: RawVehicle = doc.deserialize()?;
    validate_vehicle(&raw, path.parent().unwrap_or(Path::new(""))).map_err(|i| doc.error(i))
}

/// Read the `[[robustness.guesses]]` of another file (`ascent robustness --guesses FILE`;
/// other top-level keys are ignored, so a mission file serves), checked against
/// `mission`'s site and start like the mission's own guesses.
pub fn load_guesses(path: &Path, mission: &Mission) -> Result<Vec<RobustnessGuess>, InputError> {
    let text = read(path, None)?;
    let doc = Doc::parse(path, &text, &[])?;
    let raw: RawGuessFile = doc.deserialize()?;
    validate_robustness(
        &raw.robustness,
        &mission.site,
        &mission.start,
        &mission.vehicle,
    )
    .map_err(|i| doc.error(i))
}

/// Largest mission, vehicle or guess file read (bytes): the shipped files are under
/// 10 KiB; a megabyte of TOML is no hand-written mission, and the cap keeps a device or
/// a runaway file from being read without limit.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Read a regular file of at most [`MAX_FILE_BYTES`] (never a device, a FIFO or a
/// directory); a vehicle file that cannot be read is reported on the mission's `vehicle`
/// key.
fn read(path: &Path, referrer: Option<&Doc>) -> Result<String, InputError> {
    read_limited(path).map_err(|e| match referrer {
        Some(doc) => doc.error(Issue {
            field: "vehicle".into(),
            message: format!("cannot read vehicle file {}: {e}", path.display()),
        }),
        None => InputError::new(
            path.display().to_string(),
            "",
            format!("cannot read file: {e}"),
        ),
    })
}

/// The text of a regular UTF-8 file of at most [`MAX_FILE_BYTES`], or why not.
pub fn read_limited(path: &Path) -> Result<String, String> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a device, a FIFO or a socket)"
        };
        return Err(format!("it is {what}; expected a TOML file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(format!(
            "it has {} bytes; expected at most {MAX_FILE_BYTES} (1 MiB)",
            meta.len()
        ));
    }
    // Opened after the check: read at most one byte past the cap, in case it grew.
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!("it has more than {MAX_FILE_BYTES} bytes (1 MiB)"));
    }
    String::from_utf8(bytes).map_err(|_| "it is not UTF-8 text".to_string())
}

/// One parsed document with its source text, for locating keys.
struct Doc<'t> {
    file: String,
    text: &'t str,
    root: Spanned<DeTable<'t>>,
    overrides: &'t [Override],
}

impl<'t> Doc<'t> {
    fn parse(path: &Path, text: &'t str, overrides: &'t [Override]) -> Result<Self, InputError> {
        let file = path.display().to_string();
        let mut root = DeTable::parse(text).map_err(|e| {
            let span = e.span();
            let message = syntax_message(e.message().trim(), text, span.clone());
            let mut err = InputError::new(&file, "", message);
            if let Some((line, col)) = span.and_then(|s| line_col(text, s.start)) {
                err = err.at(line, col);
            }
            err
        })?;
        for ov in overrides {
            overrides::apply(root.get_mut(), ov)?;
        }
        Ok(Self {
            file,
            text,
            root,
            overrides,
        })
    }

    /// Deserialise the (overridden) document into a raw structure.
    fn deserialize<T: DeserializeOwned>(&self) -> Result<T, InputError> {
        let de = toml::de::Deserializer::from(self.root.clone());
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let path = if path == "." { String::new() } else { path };
            let message = user_words(e.inner().message(), &path);
            // serde names an unknown or missing key only in its message: put it in the path.
            let named = ["unknown field `", "missing field `"]
                .iter()
                .find_map(|p| message.strip_prefix(p))
                .and_then(|m| m.split_once('`'));
            let field = match named {
                Some((key, _)) if !path.ends_with(key) => super::checks::join(&path, key),
                _ => path,
            };
            let span = e.inner().span();
            self.located(field, message, span)
        })
    }

    /// Attach the file and location to a validation issue.
    fn error(&self, issue: Issue) -> InputError {
        let span = self.span_of(&issue.field);
        self.located(issue.field, issue.message, span)
    }

    fn located(
        &self,
        field: String,
        mut message: String,
        span: Option<std::ops::Range<usize>>,
    ) -> InputError {
        if let Some(ov) = self.overrides.iter().rev().find(|o| o.touches(&field)) {
            message = format!("{message} (from --set {})", ov.arg);
        }
        let mut err = InputError::new(&self.file, field, message);
        if let Some((line, col)) = span.and_then(|s| line_col(self.text, s.start)) {
            err = err.at(line, col);
        }
        err
    }

    /// Span of the value at a dotted key path, or of its nearest present parent.
    fn span_of(&self, field: &str) -> Option<std::ops::Range<usize>> {
        let parts = overrides::split_path(field)?;
        let mut span = None;
        let mut node: Option<&DeValue> = None;
        let mut table: Option<&DeTable> = Some(self.root.get_ref());
        for part in &parts {
            let next = match (table, node) {
                (Some(t), _) => t.get(part.as_str()),
                (None, Some(DeValue::Array(a))) => {
                    part.parse::<usize>().ok().and_then(|i| a.get(i))
                }
                _ => None,
            };
            let Some(next) = next else { break };
            span = Some(next.span());
            node = Some(next.get_ref());
            table = next.get_ref().as_table();
        }
        span.filter(|s| *s != SET_SPAN)
    }
}

/// A TOML syntax error in words, naming the key of a duplicate-key error (the parser
/// points at it but does not say it).
fn syntax_message(message: &str, text: &str, span: Option<std::ops::Range<usize>>) -> String {
    if !message.contains("duplicate key") {
        return message.to_string();
    }
    let key = span
        .and_then(|s| text.get(s))
        .map(|k| k.trim().trim_matches('"').trim_matches('\'').to_string())
        .filter(|k| !k.is_empty() && !k.contains('\n'));
    match key {
        Some(k) if !message.contains(&format!("`{k}`")) => {
            format!("duplicate key `{k}`: each key may appear once in a table")
        }
        _ => message.to_string(),
    }
}

/// serde's and toml's type words ("expected f64", "invalid type: string", "expected
/// struct RawTarget") in words a user knows ("expected a number, got the string ...").
/// `path` is the dotted key path of the value, for the vectors of three numbers.
pub(crate) fn user_words(message: &str, path: &str) -> String {
    let expected = |e: &str| -> String {
        let e = e.trim();
        let vector = ["position_m", "velocity_mps"]
            .iter()
            .any(|k| path.ends_with(k));
        match e {
            "f64" | "f32" => "a number".into(),
            "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number >= 0".into(),
            "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number".into(),
            "a sequence" | "a sequence of 3 elements" | "an array of length 3" if vector => {
                "an array of 3 numbers".into()
            }
            "a sequence" => "an array".into(),
            "a map" => "a table".into(),
            "a boolean" | "bool" => "true or false".into(),
            "a string" | "String" => "a string (in quotes)".into(),
            _ if e.starts_with("struct ") => "a table".into(),
            _ if e.starts_with("a sequence of") => format!("an array of{}", &e[13..]),
            _ => e.to_string(),
        }
    };
    let got = |g: &str| -> String {
        let g = g.trim();
        let value = |p: &str| {
            g.strip_prefix(p)
                .map(|v| v.trim().trim_matches('`').to_string())
        };
        if let Some(v) = value("string") {
            format!("the string {v}")
        } else if let Some(v) = value("integer") {
            format!("the whole number {v}")
        } else if let Some(v) = value("floating point") {
            format!("the number {v}")
        } else if let Some(v) = value("boolean") {
            v
        } else if g == "map" {
            "a table".into()
        } else if g == "sequence" {
            "an array".into()
        } else {
            g.to_string()
        }
    };
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((what, exp)) = rest.rsplit_once(", expected ") {
                return format!("expected {}, got {}", expected(exp), got(what));
            }
        }
    }
    if let Some(exp) = message.strip_prefix("wanted ") {
        return format!(
            "expected {}",
            exp.replace("table", "a table")
                .replace("string", "a string")
        );
    }
    message.to_string()
}

/// 1-based line and column (in characters) of a byte offset; `None` outside the text.
fn line_col(text: &str, offset: usize) -> Option<(usize, usize)> {
    if offset > text.len() || !text.is_char_boundary(offset) {
        return None;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Some((line, col))
}

#[cfg(test)]
mod tests {
    use super::{line_col, user_words};

    #[test]
    fn type_errors_are_in_user_words() {
        assert_eq!(
            user_words("invalid type: string \"x\", expected f64", "a.b"),
            "expected a number, got the string \"x\""
        );
        assert_eq!(
            user_words("invalid type: floating point `1.5`, expected u32", "id"),
            "expected a whole number >= 0, got the number 1.5"
        );
        assert_eq!(
            user_words("invalid value: integer `-1`, expected usize", "n"),
            "expected a whole number >= 0, got the whole number -1"
        );
        assert_eq!(
            user_words(
                "invalid type: integer `5`, expected struct RawTarget",
                "target"
            ),
            "expected a table, got the whole number 5"
        );
        assert_eq!(
            user_words(
                "invalid type: integer `5`, expected a sequence",
                "start.position_m"
            ),
            "expected an array of 3 numbers, got the whole number 5"
        );
        for m in [
            user_words("invalid type: string \"x\", expected f64", "a"),
            user_words("invalid type: map, expected u32", "a"),
        ] {
            for word in ["f64", "u32", "struct", "Raw", "map", "sequence"] {
                assert!(!m.contains(word), "{m}");
            }
        }
    }

    #[test]
    fn line_and_column_are_one_based() {
        let t = "a = 1\nbc = 2\n";
        assert_eq!(line_col(t, 0), Some((1, 1)));
        assert_eq!(line_col(t, 6), Some((2, 1)));
        assert_eq!(line_col(t, 11), Some((2, 6)));
        assert_eq!(line_col(t, usize::MAX), None);
    }
}
