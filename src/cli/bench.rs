//! `flexloads bench structure`: cost per Newton iteration and per time step of the
//! co-rotational HALE wing at growing mesh sizes (release build).

use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, ValueEnum};
use flexloads::reference::hale;
use flexloads::structure::{
    Configuration, Kinematics, LinearStructure, LoadCase, LoadHistory, NewtonOptions, NodalLoad,
    NonlinearStructure, TransientOptions, TransientSolver,
};
use nalgebra::Vector3;
use serde::Serialize;

use super::CliError;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Benchmark {
    /// Co-rotational HALE wing: Newton iteration and time-step cost at 20/40/80/160 elements.
    Structure,
    /// GBJ paper gust (docs/reference-aircraft.md), linear and nonlinear: trim and gust-run times.
    Gust,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[arg(value_enum)]
    benchmark: Benchmark,
    /// Element counts to measure.
    #[arg(long, value_delimiter = ',', default_values_t = [20usize, 40, 80, 160])]
    elements: Vec<usize>,
    /// Time steps per measurement.
    #[arg(long, default_value_t = 200)]
    steps: usize,
    /// Gust benchmark: run only this kinematics (both by default).
    #[arg(long, value_enum)]
    kinematics: Option<GustKinematics>,
    /// Gust benchmark: repetitions of each gust run; the fastest and the median are reported
    /// (the fastest is the machine's capability, the median shows the noise).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=100))]
    repeat: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GustKinematics {
    Linear,
    Nonlinear,
}

#[derive(Debug, Serialize)]
struct StructureRow {
    elements: usize,
    dofs: usize,
    /// One residual + tangent assembly, sparse LU (symbolic reused) and solve [µs].
    newton_iteration_us: f64,
    /// One nonlinear generalised-α step including its Newton iterations [µs].
    time_step_us: f64,
    newton_iterations_per_step: f64,
    /// Per element, relative to the smallest mesh (1 = linear growth).
    iteration_cost_per_element_ratio: f64,
}

pub fn run(args: &BenchArgs) -> Result<ExitCode, CliError> {
    match args.benchmark {
        Benchmark::Structure => structure(args),
        Benchmark::Gust => gust(args.kinematics, args.repeat as usize),
    }
}

#[derive(Debug, Serialize)]
struct GustRow {
    kinematics: Kinematics,
    trim_s: f64,
    /// Fastest of the repetitions.
    gust_run_s: f64,
    gust_run_median_s: f64,
    repetitions: usize,
    steps: usize,
    newton_iterations: usize,
    peak_root_bending_moment: f64,
}

fn gust(only: Option<GustKinematics>, repeat: usize) -> Result<ExitCode, CliError> {
    use flexloads::aero::{GustDirection, GustEncounter, GustProfile, GustSign};
    use flexloads::analysis::{
        AeroelasticModel, FlightPoint, GustRunOptions, TrimOptions, gust_response, trim,
    };
    let bench = |e: &dyn std::fmt::Display| CliError::Bench(e.to_string());
    let model = flexloads::reference::gbj(2)
        .validate()
        .map_err(|e| bench(&e))?;
    let start = Instant::now();
    let flight = FlightPoint {
        density: 1.225,
        airspeed: 140.0,
        load_factor: 1.0,
        gravity: 9.80665,
    };
    let system = AeroelasticModel::new(&model, flight, 0.02, true).map_err(|e| bench(&e))?;
    let setup_s = start.elapsed().as_secs_f64();
    let profile = GustProfile::new(24.05, 15.24, GustDirection::Vertical, GustSign::Up)
        .map_err(|e| bench(&e))?;
    let gust = GustEncounter::new(profile, 140.0, -10.0).map_err(|e| bench(&e))?;
    let options = GustRunOptions {
        duration: 10.0 / 140.0 + 1.5,
        ..GustRunOptions::default()
    };
    let mut rows = Vec::new();
    for kinematics in [Kinematics::Linear, Kinematics::Nonlinear] {
        let wanted = match only {
            None => true,
            Some(GustKinematics::Linear) => kinematics == Kinematics::Linear,
            Some(GustKinematics::Nonlinear) => kinematics == Kinematics::Nonlinear,
        };
        if !wanted {
            continue;
        }
        let start = Instant::now();
        let t = trim(&system, kinematics, &TrimOptions::default()).map_err(|e| bench(&e))?;
        let trim_s = start.elapsed().as_secs_f64();
        let mut times = Vec::with_capacity(repeat);
        let mut last = None;
        for _ in 0..repeat {
            let start = Instant::now();
            let r = gust_response(&model, &system, &t, gust, &options).map_err(|e| bench(&e))?;
            times.push(start.elapsed().as_secs_f64());
            last = Some(r);
        }
        let r = last.ok_or_else(|| CliError::Bench("no repetition ran".into()))?;
        times.sort_by(f64::total_cmp);
        let (gust_run_s, gust_run_median_s) = (times[0], times[times.len() / 2]);
        let peak = r
            .peaks
            .iter()
            .find(|p| p.name == "wing_root_right")
            .map_or(f64::NAN, |p| p.max.value);
        rows.push(GustRow {
            kinematics,
            trim_s,
            gust_run_s,
            gust_run_median_s,
            repetitions: repeat,
            steps: r.diagnostics.steps,
            newton_iterations: r.diagnostics.newton_iterations,
            peak_root_bending_moment: peak,
        });
    }
    outln!(
        "GBJ paper gust, step {} s, {:.3} s simulated, fastest and median of {repeat} runs; model set-up (structure, modes, VLM, strips) {setup_s:.3} s",
        options.step,
        options.duration
    );
    outln!(
        "{:>10} {:>9} {:>12} {:>12} {:>7} {:>12} {:>16}",
        "kinematics",
        "trim [s]",
        "gust run [s]",
        "median [s]",
        "steps",
        "Newton iters",
        "peak RBM [N·m]"
    );
    for r in &rows {
        outln!(
            "{:>10} {:>9.4} {:>12.4} {:>12.4} {:>7} {:>12} {:>16.6e}",
            format!("{:?}", r.kinematics),
            r.trim_s,
            r.gust_run_s,
            r.gust_run_median_s,
            r.steps,
            r.newton_iterations,
            r.peak_root_bending_moment
        );
    }
    eprintln!("{}", serde_json::to_string(&rows)?);
    Ok(ExitCode::SUCCESS)
}

fn structure(args: &BenchArgs) -> Result<ExitCode, CliError> {
    let mut rows: Vec<StructureRow> = Vec::new();
    for &n in &args.elements {
        let model = hale(n)
            .validate()
            .map_err(|e| CliError::Bench(e.to_string()))?;
        let linear = LinearStructure::new(&model).map_err(|e| CliError::Bench(e.to_string()))?;
        let s = NonlinearStructure::new(linear).map_err(|e| CliError::Bench(e.to_string()))?;
        let tip = model.topology().nodes.len() - 1;
        // A tip load that bends the 16 m wing to about 15 % of its span.
        let case = LoadCase {
            dead: vec![NodalLoad {
                node: tip,
                force: Vector3::new(0.0, 0.0, 30.0),
                moment: Vector3::zeros(),
            }],
            ..Default::default()
        };
        let eq = s
            .solve_static(&case, &NewtonOptions::default())
            .map_err(|e| CliError::Bench(e.to_string()))?;
        let config = eq.configuration;
        let repeats = (20_000 / n).max(20);
        let start = Instant::now();
        for _ in 0..repeats {
            let lin = s.linearise(&config, &case, 1.0, true);
            let values = lin
                .tangent
                .ok_or_else(|| CliError::Bench("no tangent".into()))?;
            let lu = s
                .factorize(values)
                .ok_or_else(|| CliError::Bench("singular tangent".into()))?;
            std::hint::black_box(NonlinearStructure::solve(&lu, &lin.residual));
        }
        let newton_iteration_us = start.elapsed().as_secs_f64() * 1e6 / repeats as f64;
        let one = |t: f64| if t > 0.0 { 0.0 } else { 1.0 };
        let mut loads = LoadHistory {
            case: &case,
            amplitude: &one,
        };
        let solver =
            TransientSolver::new(&s, None, TransientOptions::new(0.01, Kinematics::Nonlinear));
        let mut state = solver.initial_state(config.clone(), &mut loads);
        let start = Instant::now();
        let mut iterations = 0;
        for _ in 0..args.steps {
            let (next, report) = solver
                .step(&state, &mut loads)
                .map_err(|e| CliError::Bench(e.to_string()))?;
            iterations += report.iterations;
            state = next;
        }
        let time_step_us = start.elapsed().as_secs_f64() * 1e6 / args.steps as f64;
        let per_element = newton_iteration_us / n as f64;
        let base = rows
            .first()
            .map_or(per_element, |r| r.newton_iteration_us / r.elements as f64);
        let _ = Configuration::reference(&s.linear);
        rows.push(StructureRow {
            elements: n,
            dofs: s.dof_count(),
            newton_iteration_us,
            time_step_us,
            newton_iterations_per_step: iterations as f64 / args.steps as f64,
            iteration_cost_per_element_ratio: per_element / base,
        });
    }
    outln!(
        "{:>9} {:>6} {:>16} {:>14} {:>12} {:>18}",
        "elements",
        "DOFs",
        "Newton iter [µs]",
        "time step [µs]",
        "iters/step",
        "cost/element ratio"
    );
    for r in &rows {
        outln!(
            "{:>9} {:>6} {:>16.1} {:>14.1} {:>12.2} {:>18.3}",
            r.elements,
            r.dofs,
            r.newton_iteration_us,
            r.time_step_us,
            r.newton_iterations_per_step,
            r.iteration_cost_per_element_ratio
        );
    }
    eprintln!("{}", serde_json::to_string(&rows)?);
    Ok(ExitCode::SUCCESS)
}
