//! Tables of optimised curves for plots and CSV (the caller formats them).

use serde::{Deserialize, Serialize};

use super::alignment_optimiser::{
    kufver_at, minimum_length_at, optimise_kufver, optimise_minimum_length, CurveDesign,
    CurveDesignSpec,
};
use super::error::ComfortError;

/// One row: the swept parameter and the design, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignRow {
    /// The swept value (speed m/s, PCT0 fraction or Lt m).
    pub parameter: f64,
    pub design: Option<CurveDesign>,
    pub error: Option<String>,
}

fn row(parameter: f64, r: Result<CurveDesign, ComfortError>) -> DesignRow {
    match r {
        Ok(d) => DesignRow {
            parameter,
            design: Some(d),
            error: None,
        },
        Err(e) => DesignRow {
            parameter,
            design: None,
            error: Some(e.to_string()),
        },
    }
}

/// Minimum-length optimum at each speed (m/s).
pub fn minimum_length_vs_speed(spec: &CurveDesignSpec, speeds: &[f64]) -> Vec<DesignRow> {
    speeds
        .iter()
        .map(|&v| {
            row(
                v,
                optimise_minimum_length(&CurveDesignSpec { speed: v, ..*spec }),
            )
        })
        .collect()
}

/// Minimum-length optimum for each PCT limit (fractions).
pub fn minimum_length_vs_pct_limit(spec: &CurveDesignSpec, limits: &[f64]) -> Vec<DesignRow> {
    limits
        .iter()
        .map(|&p| {
            let s = CurveDesignSpec {
                pct_limit: p,
                ..*spec
            };
            row(p, optimise_minimum_length(&s))
        })
        .collect()
}

/// Kufver optimum at each speed through the same setting-out point (m).
pub fn kufver_vs_speed(spec: &CurveDesignSpec, setting_out: f64, speeds: &[f64]) -> Vec<DesignRow> {
    speeds
        .iter()
        .map(|&v| {
            row(
                v,
                optimise_kufver(&CurveDesignSpec { speed: v, ..*spec }, setting_out),
            )
        })
        .collect()
}

/// Shortest feasible curve for each transition length (Ltotal vs Lt).
pub fn total_length_vs_transition(spec: &CurveDesignSpec, lengths: &[f64]) -> Vec<DesignRow> {
    lengths
        .iter()
        .map(|&lt| row(lt, minimum_length_at(spec, lt)))
        .collect()
}

/// Least PCT through the setting-out point for each transition length (PCT vs Lt).
pub fn pct_vs_transition(
    spec: &CurveDesignSpec,
    setting_out: f64,
    lengths: &[f64],
) -> Vec<DesignRow> {
    lengths
        .iter()
        .map(|&lt| row(lt, kufver_at(spec, setting_out, lt)))
        .collect()
}
