//! The size of a study a definition may ask for, checked before anything is planned: planning
//! applies and validates the model once per grid point (cost ∝ points × model size), and the
//! service runs every analysis. A paper-size study (GBJ: 6 parameters, 2 gusts, 79 grid
//! points) is far inside these bounds. Entries repeated exactly are refused: they ask for the
//! same analyses and the same ζ twice.

use std::collections::BTreeMap;

use super::range::ParameterRange;
use crate::model::ValidationIssue;

/// Most parameter entries of one study.
pub const MAX_PARAMETERS: usize = 50;
/// Most explicit gusts, and most gradients of a CS-25 sweep (each flown up and down).
pub const MAX_GUSTS: usize = 50;
/// Most grid points over all parameters before sharing (each one model to apply and validate).
pub const MAX_DESIGN_POINTS: usize = 1000;
/// Most analyses before sharing: grid points × gusts × 2 kinematics.
pub const MAX_REQUESTED_ANALYSES: usize = 20_000;

/// Most repeated entries reported one by one; the rest are counted in one more issue.
const REPORTED_REPEATS: usize = 10;

const TOO_LARGE: &str = "too_large";
const DUPLICATE: &str = "duplicate_entry";

/// Every bound the definition exceeds and every entry that repeats an earlier one.
pub fn size_issues<G: serde::Serialize + Copy>(
    parameters: &[ParameterRange],
    gusts: &[G],
    cs25_gradients: Option<usize>,
) -> Vec<ValidationIssue> {
    let mut out = Vec::new();
    let mut bound = |path: &str, what: &str, limit: usize, found: usize| {
        if found > limit {
            out.push(ValidationIssue {
                path: path.into(),
                code: TOO_LARGE,
                expected: format!("at most {limit} {what}"),
                found: found.to_string(),
            });
        }
    };
    bound(
        "$.parameters",
        "parameter entries",
        MAX_PARAMETERS,
        parameters.len(),
    );
    bound("$.gusts", "gusts", MAX_GUSTS, gusts.len());
    if let Some(gradients) = cs25_gradients {
        bound("$.cs25_sweep.gradients", "gradients", MAX_GUSTS, gradients);
    }
    let points: usize = parameters
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.grid(&format!("$.parameters[{i}]")).ok())
        .map(|g| g.len())
        .sum();
    bound(
        "$.parameters",
        "grid points over all parameters",
        MAX_DESIGN_POINTS,
        points,
    );
    let gust_count = gusts.len() + 2 * cs25_gradients.unwrap_or(0);
    bound(
        "$.parameters",
        "analyses (grid points × gusts × 2 kinematics)",
        MAX_REQUESTED_ANALYSES,
        points.saturating_mul(gust_count).saturating_mul(2),
    );
    out.extend(repeated(
        "$.parameters",
        parameters.iter().map(|p| {
            let mut p = p.clone();
            p.label = None;
            p
        }),
    ));
    out.extend(repeated("$.gusts", gusts.iter().copied()));
    out
}

/// `list[j]` equal to an earlier `list[i]` (compared by their JSON text; O(n log n)), the
/// first [`REPORTED_REPEATS`] of them by path.
fn repeated<T: serde::Serialize>(
    list: &str,
    items: impl Iterator<Item = T>,
) -> Vec<ValidationIssue> {
    let mut first: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = Vec::new();
    let mut repeats = 0usize;
    for (j, item) in items.enumerate() {
        let text = serde_json::to_string(&item).unwrap_or_default();
        match first.get(&text) {
            Some(&i) => {
                repeats += 1;
                if repeats <= REPORTED_REPEATS {
                    out.push(ValidationIssue {
                        path: format!("{list}[{j}]"),
                        code: DUPLICATE,
                        expected: format!("an entry different from every other in {list}"),
                        found: format!("the same entry as {list}[{i}]"),
                    });
                }
            }
            None => {
                first.insert(text, j);
            }
        }
    }
    if repeats > REPORTED_REPEATS {
        out.push(ValidationIssue {
            path: list.into(),
            code: DUPLICATE,
            expected: format!("entries different from every other in {list}"),
            found: format!("{} more repeated entries", repeats - REPORTED_REPEATS),
        });
    }
    out
}
