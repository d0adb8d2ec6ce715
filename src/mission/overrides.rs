//! `--set key.path=value`: change one key of the parsed TOML document before it is
//! deserialised. The value is read as a TOML value (`285.2`, `true`, `[1, 2]`,
//! `{ radius_km = 6600 }`), and failing that as a string (`fd`). Keys `vehicle.<path>`
//! go to the vehicle file; `vehicle=<file>` replaces the vehicle file itself.
//!
//! Everything an override inserts carries the span [`SET_SPAN`], which lies outside any
//! file, so errors about it are reported as coming from the command line.

use super::InputError;
use std::borrow::Cow;
use toml::de::{DeArray, DeTable, DeValue};
use toml::Spanned;

/// Span given to every key and value inserted by an override.
pub const SET_SPAN: std::ops::Range<usize> = usize::MAX..usize::MAX;

/// The "file" named by errors in `--set` arguments themselves.
pub const SET_SOURCE: &str = "--set";

/// One parsed `--set` argument.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The argument as given, `key.path=value`.
    pub arg: String,
    /// Key path split at dots and brackets: `segments[1].name` -> `segments`, `1`, `name`.
    pub path: Vec<String>,
    pub value: String,
}

impl Override {
    /// Parse `key.path=value`.
    pub fn parse(arg: &str) -> Result<Self, InputError> {
        let Some((key, value)) = arg.split_once('=') else {
            return Err(InputError::new(
                SET_SOURCE,
                arg,
                "expected KEY=VALUE, e.g. target.insertion_altitude_km=285.2",
            ));
        };
        let key = key.trim();
        let path = split_path(key).ok_or_else(|| {
            InputError::new(
                SET_SOURCE,
                key,
                "expected a dotted key path such as endo.solver",
            )
        })?;
        Ok(Self {
            arg: arg.to_string(),
            path,
            value: value.trim().to_string(),
        })
    }

    /// The dotted key path, e.g. `target.insertion_altitude_km`.
    pub fn key(&self) -> String {
        self.path.join(".")
    }

    /// The value as a TOML value, else as a string; every span set to [`SET_SPAN`].
    fn toml_value(&self) -> Spanned<DeValue<'_>> {
        match DeValue::parse(&self.value) {
            Ok(v) => respan(v),
            Err(_) => Spanned::new(
                SET_SPAN,
                DeValue::String(Cow::Borrowed(self.value.as_str())),
            ),
        }
    }

    /// Whether this override set `field` (a dotted path as in error messages) or one of
    /// its parents or children.
    pub fn touches(&self, field: &str) -> bool {
        let Some(f) = split_path(field) else {
            return false;
        };
        let n = f.len().min(self.path.len());
        n > 0 && f[..n] == self.path[..n]
    }
}

/// Split `a.b[2].c` into `a`, `b`, `2`, `c`; `None` if any part is empty.
pub fn split_path(key: &str) -> Option<Vec<String>> {
    let flat = key.replace('[', ".").replace(']', "");
    let parts: Vec<String> = flat.split('.').map(|s| s.trim().to_string()).collect();
    if parts.iter().any(|p| p.is_empty()) {
        None
    } else {
        Some(parts)
    }
}

fn respan<'v>(v: Spanned<DeValue<'v>>) -> Spanned<DeValue<'v>> {
    let inner = match v.into_inner() {
        DeValue::Array(a) => {
            let mut out = DeArray::new();
            for item in a.iter() {
                out.push(respan(item.clone()));
            }
            DeValue::Array(out)
        }
        DeValue::Table(t) => {
            let mut out = DeTable::new();
            for (k, item) in t.iter() {
                out.insert(
                    Spanned::new(SET_SPAN, k.get_ref().clone()),
                    respan(item.clone()),
                );
            }
            DeValue::Table(out)
        }
        other => other,
    };
    Spanned::new(SET_SPAN, inner)
}

fn set_error(ov: &Override, upto: usize, what: &str) -> InputError {
    InputError::new(
        SET_SOURCE,
        ov.key(),
        format!(
            "cannot set {}: `{}` is {what}",
            ov.arg,
            ov.path[..upto].join(".")
        ),
    )
}

/// Apply one override to a document (missing tables on the way are created).
pub fn apply<'t>(root: &mut DeTable<'t>, ov: &'t Override) -> Result<(), InputError> {
    set_in_table(root, ov, 0)
}

/// Set `ov.path[depth..]` below a table.
fn set_in_table<'t>(
    table: &mut DeTable<'t>,
    ov: &'t Override,
    depth: usize,
) -> Result<(), InputError> {
    let key = &ov.path[depth];
    if depth + 1 == ov.path.len() {
        table.insert(
            Spanned::new(SET_SPAN, Cow::Owned(key.clone())),
            ov.toml_value(),
        );
        return Ok(());
    }
    if !table.contains_key(key.as_str()) {
        table.insert(
            Spanned::new(SET_SPAN, Cow::Owned(key.clone())),
            Spanned::new(SET_SPAN, DeValue::Table(DeTable::new())),
        );
    }
    match table.get_mut(key.as_str()) {
        Some(node) => set_below(node.get_mut(), ov, depth + 1),
        None => Err(set_error(ov, depth + 1, "missing")),
    }
}

/// Set `ov.path[depth..]` below a value (a table, or an array indexed by number).
fn set_below<'t>(node: &mut DeValue<'t>, ov: &'t Override, depth: usize) -> Result<(), InputError> {
    match node {
        DeValue::Table(t) => set_in_table(t, ov, depth),
        DeValue::Array(items) => {
            let len = items.len();
            let index = ov.path[depth]
                .parse::<usize>()
                .ok()
                .filter(|&i| i < len)
                .ok_or_else(|| {
                    set_error(
                        ov,
                        depth,
                        &format!("an array of {len} entries; expected an index in [0, {len})"),
                    )
                })?;
            let slot = &mut (**items)[index];
            if depth + 1 == ov.path.len() {
                *slot = ov.toml_value();
                Ok(())
            } else {
                set_below(slot.get_mut(), ov, depth + 1)
            }
        }
        other => Err(set_error(
            ov,
            depth,
            &format!("a {}, not a table", other.type_str()),
        )),
    }
}
