//! `flexloads model validate|summary`.

use std::path::Path;
use std::process::ExitCode;

use flexloads::analysis::ModelSummary;
use flexloads::model::{ModelError, ValidatedModel, parse_and_validate};
use serde_json::json;

use super::{CliError, read};

fn load(file: &Path) -> Result<Result<ValidatedModel, ModelError>, CliError> {
    Ok(parse_and_validate(&read(file)?))
}

fn report_invalid(e: &ModelError) -> ExitCode {
    let issues = e.issues();
    eprintln!("invalid model: {} error(s)", issues.len());
    for i in &issues {
        eprintln!("  {i}");
    }
    ExitCode::from(1)
}

pub fn validate(file: &Path) -> Result<ExitCode, CliError> {
    match load(file)? {
        Ok(m) => {
            outln!(
                "{}",
                serde_json::to_string_pretty(
                    &json!({"valid": true, "errors": [], "warnings": m.warnings()})
                )?
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(e) => {
            outln!(
                "{}",
                serde_json::to_string_pretty(
                    &json!({"valid": false, "errors": e.issues(), "warnings": []})
                )?
            );
            Ok(ExitCode::from(1))
        }
    }
}

pub fn summary(file: &Path, table: bool, modes: usize) -> Result<ExitCode, CliError> {
    let model = match load(file)? {
        Ok(m) => m,
        Err(e) => return Ok(report_invalid(&e)),
    };
    let s = ModelSummary::compute(&model, modes)?;
    if table {
        out!("{}", render_table(&s));
    } else {
        outln!("{}", serde_json::to_string_pretty(&s)?);
    }
    Ok(ExitCode::SUCCESS)
}

fn render_table(s: &ModelSummary) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(out, "model            {}", s.name);
    let _ = writeln!(out, "mass             {:.1} kg", s.mass);
    let _ = writeln!(
        out,
        "CG               x {:.4}  y {:.4}  z {:.4} m",
        s.cg[0], s.cg[1], s.cg[2]
    );
    if let Some(f) = s.cg_fraction_of_mac {
        let _ = writeln!(out, "CG / MAC         {:.2} %", 100.0 * f);
    }
    let j = &s.inertia_about_cg;
    let _ = writeln!(
        out,
        "inertia about CG Ixx {:.4e}  Iyy {:.4e}  Izz {:.4e}  Ixz {:.4e} kg·m²",
        j[0][0], j[1][1], j[2][2], j[0][2]
    );
    if let Some(w) = &s.wing {
        let _ = writeln!(
            out,
            "wing             area {:.3} m²  span {:.3} m  MAC {:.4} m (LE at x {:.4} m)",
            w.area, w.span, w.mac, w.mac_leading_edge_x
        );
    }
    if let Some(a) = &s.aerodynamics {
        let tail = a
            .downwash_gradient_at_tail
            .map_or(String::new(), |d| format!("  dε/dα at the tail {d:.4}"));
        let _ = writeln!(
            out,
            "aerodynamics     C_Lα {:.4} /rad (S = {:.2} m², {} VLM panels){tail}",
            a.cl_alpha, a.reference_area, a.panels
        );
        let line: Vec<String> = a
            .wing_lift_slope
            .iter()
            .filter(|w| w.y >= 0.0)
            .map(|w| format!("{:.2}:{:.3}", w.y, w.ratio_to_2pi))
            .collect();
        let _ = writeln!(out, "wing c_lα/2π     (y:ratio) {}", line.join("  "));
    }
    let c = &s.counts;
    let _ = writeln!(
        out,
        "counts           {} components, {} nodes, {} elements, {} masses, {} links, {} DOFs",
        c.components, c.nodes, c.elements, c.lumped_masses, c.rigid_links, c.dofs
    );
    let mut modes =
        super::table::table(&["mode", "ω [rad/s]", "f [Hz]", "description"], &[0, 1, 2]);
    for m in &s.modes {
        let corr = m
            .description
            .mirror_correlation
            .map_or(String::new(), |c| format!("  (mirror {c:+.4})"));
        modes.add_row(vec![
            m.index.to_string(),
            format!("{:.4}", m.omega),
            format!("{:.4}", m.frequency_hz),
            format!("{}{corr}", m.description.text),
        ]);
    }
    let _ = writeln!(out, "\n{modes}");
    if !s.warnings.is_empty() {
        let _ = writeln!(out, "\nwarnings");
        for w in &s.warnings {
            let _ = writeln!(out, "  {w}");
        }
    }
    out
}
