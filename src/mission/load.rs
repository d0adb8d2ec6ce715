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

/// Read a file; a missing vehicle file is reported on the mission's `vehicle` key.
fn read(path: &Path, referrer: Option<&Doc>) -> Result<String, InputError> {
    std::fs::read_to_string(path).map_err(|e| match referrer {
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
            let mut err = InputError::new(&file, "", e.message().trim());
            if let Some((line, col)) = e.span().and_then(|s| line_col(text, s.start)) {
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
            let message = e.inner().message().to_string();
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
    use super::line_col;

    #[test]
    fn line_and_column_are_one_based() {
        let t = "a = 1\nbc = 2\n";
        assert_eq!(line_col(t, 0), Some((1, 1)));
        assert_eq!(line_col(t, 6), Some((2, 1)));
        assert_eq!(line_col(t, 11), Some((2, 6)));
        assert_eq!(line_col(t, usize::MAX), None);
    }
}
