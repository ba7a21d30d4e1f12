//! One parameter of a model object: its value (SI), where it came from, and the text
//! the user typed (so `save` writes back exactly what was given).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Where a value came from, shown by `show`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Provenance {
    /// The built-in default of the key.
    Default,
    /// Loaded by `preset NAME`; `source` names the entry it came from (e.g. a TOML key).
    Preset { preset: String, source: String },
    /// Given by the user.
    User,
}

impl fmt::Display for Provenance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Provenance::Default => write!(f, "default"),
            Provenance::Preset { preset, source } if source.is_empty() => {
                write!(f, "preset {preset}")
            }
            Provenance::Preset { preset, source } => write!(f, "preset {preset}: {source}"),
            Provenance::User => write!(f, "user"),
        }
    }
}

/// A parameter value, numbers in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ParamValue {
    Number(f64),
    Int(i64),
    /// A choice or the name of another object.
    Word(String),
    /// Free text (a path, a label).
    Text(String),
    Bool(bool),
    List(Vec<ParamValue>),
}

impl ParamValue {
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            ParamValue::Number(v) => Some(*v),
            ParamValue::Int(v) => Some(*v as f64),
            _ => None,
        }
    }
    pub fn as_word(&self) -> Option<&str> {
        match self {
            ParamValue::Word(w) | ParamValue::Text(w) => Some(w),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Param {
    pub value: ParamValue,
    pub provenance: Provenance,
    /// The value as the user wrote it, e.g. `430 km/h`; `None` for defaults/presets.
    pub text: Option<String>,
}

impl Param {
    pub fn default(value: ParamValue) -> Self {
        Param {
            value,
            provenance: Provenance::Default,
            text: None,
        }
    }
    pub fn preset(value: ParamValue, preset: &str, source: &str) -> Self {
        Param {
            value,
            provenance: Provenance::Preset {
                preset: preset.into(),
                source: source.into(),
            },
            text: None,
        }
    }
    pub fn user(value: ParamValue, text: String) -> Self {
        Param {
            value,
            provenance: Provenance::User,
            text: Some(text),
        }
    }
}
