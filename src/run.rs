//! `tribodem run`.

use anyhow::{Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use tribodem_core::{EnergyLedger, Position, Reaction, RigidBody, RunOutcome};
use tribodem_scenarios::{Experiment, Scenario};

/// Arguments of `tribodem run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scenario file (.ron); the bundled default experiment when absent. `bundled:NAME`
    /// picks another bundled scenario.
    pub scenario: Option<String>,
    /// Recording to write (default: NAME.mcap in the current directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (0 = all cores); results are identical for any value.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Run this many steps instead of the scenario's total.
    #[arg(long)]
    pub steps: Option<u64>,
    /// Write a JSON summary here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Do not record (for benchmarks).
    #[arg(long)]
    pub no_record: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write a run report (index.html with the summary, plots and frames) into this folder.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Change one pair law parameter: `A,B,NAME=VALUE` or `A,B,BETWEEN,NAME=VALUE` (SI),
    /// e.g. `WC,LZO,work_of_adhesion=0`; repeatable. The recording embeds the changed
    /// scenario, so replay and restart run what was run.
    #[arg(long = "law", value_name = "A,B[,BETWEEN],NAME=VALUE")]
    pub laws: Vec<String>,
    /// NSCD runs: write the contact problem of these steps (1-based, comma-separated) to
    /// `--dump-nscd DIR/step-N.fc2d`, in Siconos' fc2d form with our own solutions at
    /// `--dump-tolerances`, for `bench/siconos.sh`. The run itself is unchanged.
    #[arg(long, value_delimiter = ',', requires = "dump_nscd")]
    pub dump_nscd_steps: Vec<u64>,
    /// Folder of the NSCD problem files (see `--dump-nscd-steps`).
    #[arg(long, requires = "dump_nscd_steps")]
    pub dump_nscd: Option<PathBuf>,
    /// Tolerances (LMGC90 norm) at which our NLGS also solves each written problem from the
    /// same warm start, at most 100,000 sweeps each.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "1.666e-4,1.666e-5,1.666e-6"
    )]
    pub dump_tolerances: Vec<f64>,
}

/// Apply `--law A,B[,BETWEEN],NAME=VALUE` changes to a scenario text; the changed scenario
/// comes back as RON.
pub fn with_law_changes(text: &str, source: &str, changes: &[String]) -> Result<String> {
    if changes.is_empty() {
        return Ok(text.to_owned());
    }
    let mut scenario = tribodem_scenarios::parse(text, source)?;
    for change in changes {
        let bad = || {
            anyhow::anyhow!(
                "--law {change}: expected A,B,NAME=VALUE or A,B,BETWEEN,NAME=VALUE (e.g. WC,LZO,work_of_adhesion=0)"
            )
        };
        let parts: Vec<&str> = change.split(',').map(str::trim).collect();
        let (a, b, between, assignment) = match parts.as_slice() {
            [a, b, assignment] => (*a, *b, "any", *assignment),
            [a, b, between, assignment] => (*a, *b, *between, *assignment),
            _ => return Err(bad()),
        };
        let (name, value) = assignment.split_once('=').ok_or_else(bad)?;
        let value: f64 = value
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--law {change}: `{value}` is not a number"))?;
        let between = tribodem_scenarios::PairGroups::parse(between)
            .map_err(|e| anyhow::anyhow!("--law {change}: {e}"))?;
        scenario
            .set_law_parameter((a, b), between, name.trim(), value)
            .map_err(|e| anyhow::anyhow!("--law {change}: {e}"))?;
    }
    let pretty = ron::ser::PrettyConfig::default();
    let changed = ron::ser::to_string_pretty(&scenario, pretty)?;
    Ok(format!(
        "// {source} with {}\n{changed}\n",
        changes.join("; ")
    ))
}

/// Refuse `--dump-nscd` for a scenario that NSCD does not run, or with a tolerance that is
/// not a positive number, before the experiment is built.
fn check_nscd_dump(scenario: &Scenario, source: &str, tolerances: &[f64]) -> Result<()> {
    if !matches!(scenario.solver, tribodem_scenarios::SolverSpec::Nscd { .. }) {
        anyhow::bail!("--dump-nscd: scenario {source} is not run by solver nscd");
    }
    if let Some(bad) = tolerances.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
        anyhow::bail!("--dump-tolerances {bad}: a tolerance must be a positive number");
    }
    Ok(())
}

/// The scenario text and where it came from.
pub fn load_scenario(arg: Option<&str>) -> Result<(String, String)> {
    match arg {
        None => Ok((
            tribodem_scenarios::bundled("default").unwrap().to_owned(),
            "bundled:default".into(),
        )),
        Some(name) if name.starts_with("bundled:") => {
            let key = &name["bundled:".len()..];
            let text = tribodem_scenarios::bundled(key).with_context(|| {
                let names: Vec<&str> = tribodem_scenarios::BUNDLED
                    .iter()
                    .map(|(n, _)| *n)
                    .collect();
                format!("no bundled scenario `{key}`; bundled: {}", names.join(", "))
            })?;
            Ok((text.to_owned(), name.to_owned()))
        }
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read scenario {path}"))?;
            Ok((text, path.to_owned()))
        }
    }
}

/// Kinetic energy of the particles as the scenario sets them moving (J): the budget's
/// starting value, since the first gather books no external work for it.
fn initial_kinetic_energy(world: &mut bevy_ecs::world::World) -> f64 {
    let mut q = world.query::<(
        &tribodem_core::Mass,
        &tribodem_core::MomentOfInertia,
        &tribodem_core::Velocity,
        &tribodem_core::AngularVelocity,
    )>();
    q.iter(world)
        .map(|(m, i, v, w)| 0.5 * m.0 * v.0.length_squared() + 0.5 * i.0 * w.0 * w.0)
        .filter(|e| e.is_finite())
        .sum()
}

/// Largest energy-balance error (of the largest energy seen) a run may end with unremarked:
/// the blow-up check's tolerance.
pub const ENERGY_BALANCE_WARNING: f64 = 0.1;

/// A warning when the energy budget ends off balance: energy that came from nothing (a law
/// that creates it, a time step too large for a slow drift) or that the initial state held
/// (particles placed overlapping release it). The blow-up check watches the drift from the
/// first step; this also catches what was there from the start.
pub fn energy_warning(balance_error: f64) -> Option<String> {
    (balance_error.abs() > ENERGY_BALANCE_WARNING).then(|| {
        format!(
            "the energy budget ends off balance by {:.1} % of the largest energy seen: energy created by the model or held by the initial state (overlapping particles); check the time step and the initial overlaps before trusting the energies",
            100.0 * balance_error
        )
    })
}

/// A file name made of a scenario name: letters, digits, `-`, `_` and inner dots kept,
/// anything else (path separators, `..`) replaced by `_`, so that a name such as
/// `"../../x"` or `"/etc/x"` cannot write outside the current folder; `run` when empty.
pub fn file_name_of(name: &str) -> String {
    let chars: Vec<char> = name.chars().collect();
    let safe: String = (0..chars.len())
        .map(|k| {
            let c = chars[k];
            let inner_dot = c == '.'
                && k > 0
                && chars[k - 1].is_alphanumeric()
                && chars.get(k + 1).is_some_and(|n| n.is_alphanumeric());
            if c.is_alphanumeric() || matches!(c, '-' | '_') || inner_dot {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() {
        "run".into()
    } else {
        safe
    }
}

/// Refuse outputs that name an input or each other (the input would be overwritten).
pub fn check_outputs(
    outputs: &[(&str, Option<&Path>)],
    inputs: &[(&str, Option<&Path>)],
) -> Result<()> {
    let outputs: Vec<(&str, &Path)> = outputs
        .iter()
        .filter_map(|(flag, p)| p.map(|p| (*flag, p)))
        .collect();
    for (k, (flag, path)) in outputs.iter().enumerate() {
        for (what, input) in inputs.iter().filter_map(|(w, p)| p.map(|p| (*w, p))) {
            if tribodem_io::same_file(path, input) {
                anyhow::bail!(
                    "{flag} {} is {what}: it would be overwritten; choose another output",
                    path.display()
                );
            }
        }
        for (other, other_path) in &outputs[k + 1..] {
            if tribodem_io::same_file(path, other_path) {
                anyhow::bail!(
                    "{flag} and {other} both name {}: one would overwrite the other",
                    path.display()
                );
            }
        }
    }
    Ok(())
}

/// A run summary (`--json`).
#[derive(Serialize, Debug)]
pub struct Summary {
    pub scenario: String,
    pub name: String,
    pub completed: bool,
    /// The signal (SIGINT, SIGTERM) that stopped the run after a whole step, if one did.
    pub interrupted: Option<String>,
    pub diagnosis: Option<String>,
    pub steps: u64,
    pub time: f64,
    pub particles: usize,
    pub threads: usize,
    pub wall_seconds: f64,
    pub particle_steps_per_second: f64,
    pub time_step: f64,
    pub critical_time_step: f64,
    pub critical_mode: String,
    pub rayleigh_time_step: Option<f64>,
    pub energy: EnergySummary,
    /// What a reader of these numbers should know (an energy budget that does not balance).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    pub bodies: Vec<BodySummary>,
    pub recording: Option<String>,
    /// Per-cycle wear numbers of a `wear` measurement.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cycles: Option<Vec<tribodem_solvers::measure::wear::CycleRecord>>,
    /// Bead force–displacement numbers of an `indentation` measurement (`max_force`,
    /// `adhesive_force`, `transferred_particles`, ...).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub indentation: Option<tribodem_solvers::measure::indentation::IndentationSummary>,
    /// NLGS statistics of an `nscd` run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nscd: Option<NscdSummary>,
}

/// NLGS statistics of an NSCD run.
#[derive(Serialize, Debug)]
pub struct NscdSummary {
    /// NLGS sweeps over the run.
    pub sweeps: u64,
    /// Local solves (contact-iterations).
    pub contact_iterations: u64,
    /// Contact-iterations per second of wall time.
    pub contact_iterations_per_second: f64,
    /// Steps that reached the iteration cap without the tolerance.
    pub unconverged_steps: u64,
    /// The first of them.
    pub first_unconverged_step: Option<u64>,
}

#[derive(Serialize, Debug)]
pub struct EnergySummary {
    pub kinetic: f64,
    pub elastic: f64,
    pub friction: f64,
    pub damping: f64,
    pub local_damping: f64,
    pub bond_failure: f64,
    pub external_work: f64,
    /// (kinetic + stored + dissipated − external work − initial kinetic energy) / the
    /// largest energy magnitude: energy created (> 0) or lost (< 0) by the numerics.
    pub balance_error: f64,
}

#[derive(Serialize, Debug)]
pub struct BodySummary {
    pub name: String,
    /// Inertial number at the end, I = γ̇ d √(ρ/p) (see `InertialNumberInputs`).
    pub inertial_number: f64,
    pub x: f64,
    pub y: f64,
    pub reaction_x: f64,
    pub reaction_y: f64,
}

/// Build the experiment of a scenario text, with an optional recording.
pub fn prepare(
    text: &str,
    source: &str,
    threads: usize,
    steps: Option<u64>,
    out: Option<&Path>,
) -> Result<(Scenario, Experiment)> {
    let version = env!("CARGO_PKG_VERSION");
    Ok(tribodem_scenarios::prepare(
        text, source, threads, steps, out, version,
    )?)
}

pub fn run(args: RunArgs) -> Result<ExitCode> {
    let (text, source) = load_scenario(args.scenario.as_deref())?;
    let text = with_law_changes(&text, &source, &args.laws)?;
    let parsed = tribodem_scenarios::parse(&text, &source)?;
    if args.dump_nscd.is_some() {
        check_nscd_dump(&parsed, &source, &args.dump_tolerances)?;
    }
    let name = parsed.name;
    if args.no_record && args.out.is_some() {
        anyhow::bail!("--no-record and --out contradict each other: drop one of them");
    }
    let out = (!args.no_record).then(|| {
        args.out
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.mcap", file_name_of(&name))))
    });
    let scenario_file = (!source.starts_with("bundled:")).then(|| PathBuf::from(&source));
    check_outputs(
        &[("--out", out.as_deref()), ("--json", args.json.as_deref())],
        &[("the scenario", scenario_file.as_deref())],
    )?;
    let (scenario, mut experiment) =
        prepare(&text, &source, args.threads, args.steps, out.as_deref())?;
    let info = experiment.info.clone();
    let sim = &mut experiment.simulation;
    let threads = sim.pool.current_num_threads();
    if let Some(dir) = &args.dump_nscd {
        sim.world.insert_resource(tribodem_solvers::nscd::NscdDump {
            steps: args.dump_nscd_steps.clone(),
            dir: dir.clone(),
            tolerances: args.dump_tolerances.clone(),
            max_sweeps: 100_000,
        });
    }
    if !args.quiet {
        let limit = if info.critical_time_step.is_finite() {
            format!(
                "{:.3} of the critical {:.3e} s, {}",
                info.time_step_ratio, info.critical_time_step, info.critical_mode
            )
        } else {
            info.critical_mode.clone()
        };
        eprintln!(
            "{}: {} particles, {} walls, {} steps of {:.3e} s ({limit}), {} thread(s)",
            scenario.name,
            info.particles,
            info.walls,
            info.total_steps,
            scenario.time_step,
            threads
        );
    }
    sim.interrupt = crate::interrupt::flag();
    let initial_energy = initial_kinetic_energy(&mut sim.world);
    tribodem_solvers::shared::record_initial_state(&mut sim.world);
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(info.total_steps)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} steps  t = {msg}  {per_sec}  eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let started = Instant::now();
    let update = (info.total_steps / 200).max(1);
    let outcome = sim.run(info.total_steps, |clock| {
        if clock.step % update == 0 {
            bar.set_message(format!("{:.4e} s", clock.time));
            bar.set_position(clock.step);
        }
    });
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let finish = sim.finish_recording();
    let clock = sim.clock();
    let ledger = *sim.world.resource::<EnergyLedger>();
    let mut bodies = Vec::new();
    let inertial = *sim.world.resource::<tribodem_core::InertialNumberInputs>();
    let mut q = sim.world.query::<(
        &RigidBody,
        &Position,
        &Reaction,
        &tribodem_core::Velocity,
        &tribodem_core::Radius,
    )>();
    for (b, x, r, v, radius) in q.iter(&sim.world) {
        bodies.push(BodySummary {
            name: b.name.clone(),
            inertial_number: inertial.inertial_number(radius.0, v.0.length(), r.0.length()),
            x: x.0.x,
            y: x.0.y,
            reaction_x: r.0.x,
            reaction_y: r.0.y,
        });
    }
    let scale = (ledger.kinetic
        + ledger.stored.abs()
        + ledger.friction.abs()
        + ledger.damping.abs()
        + ledger.local_damping
        + ledger.bond_failure
        + ledger.external_work.abs())
    .max(f64::MIN_POSITIVE);
    let balance_error = (ledger.balance() - initial_energy) / scale;
    let (completed, diagnosis) = match &outcome {
        RunOutcome::Completed { .. } => (true, None),
        RunOutcome::Interrupted { .. } => (false, None),
        RunOutcome::Halted { diagnosis, .. } => (false, Some(diagnosis.clone())),
    };
    let interrupted = matches!(outcome, RunOutcome::Interrupted { .. }).then(|| {
        crate::interrupt::received()
            .unwrap_or("a signal")
            .to_owned()
    });
    let summary = Summary {
        scenario: source,
        name: scenario.name.clone(),
        completed,
        interrupted: interrupted.clone(),
        diagnosis: diagnosis.clone(),
        steps: clock.step,
        time: clock.time,
        particles: info.particles,
        threads,
        wall_seconds: wall,
        particle_steps_per_second: info.particles as f64 * clock.step as f64 / wall.max(1e-9),
        time_step: scenario.time_step,
        critical_time_step: info.critical_time_step,
        critical_mode: info.critical_mode.clone(),
        rayleigh_time_step: info.rayleigh_time_step,
        energy: EnergySummary {
            kinetic: ledger.kinetic,
            elastic: ledger.stored,
            friction: ledger.friction,
            damping: ledger.damping,
            local_damping: ledger.local_damping,
            bond_failure: ledger.bond_failure,
            external_work: ledger.external_work,
            balance_error,
        },
        warnings: energy_warning(balance_error).into_iter().collect(),
        bodies,
        recording: out.as_ref().map(|p| p.display().to_string()),
        cycles: experiment
            .simulation
            .world
            .get_resource::<tribodem_solvers::measure::wear::WearProbe>()
            .map(|w| w.cycles.clone()),
        indentation: experiment
            .simulation
            .world
            .get_resource::<tribodem_solvers::measure::indentation::IndentationProbe>()
            .map(|p| p.summary.clone()),
        nscd: experiment
            .simulation
            .world
            .get_resource::<tribodem_solvers::nscd::NscdStats>()
            .map(|s| NscdSummary {
                sweeps: s.sweeps,
                contact_iterations: s.local_solves,
                contact_iterations_per_second: s.local_solves as f64 / wall.max(1e-9),
                unconverged_steps: s.unconverged_steps,
                first_unconverged_step: s.first_unconverged_step,
            }),
    };
    if let Some(path) = &args.json {
        tribodem_io::write_atomic(path, serde_json::to_string_pretty(&summary)?)?;
    }
    for w in &summary.warnings {
        eprintln!("warning: {w}");
    }
    if !args.quiet {
        eprintln!(
            "{} steps in {:.2} s: {:.3e} particle-steps/s; energy balance error {:.2e} of the largest energy",
            clock.step, wall, summary.particle_steps_per_second, summary.energy.balance_error
        );
        for b in &summary.bodies {
            eprintln!(
                "  body {}: position ({:.6e}, {:.6e}) m, reaction ({:.4e}, {:.4e}) N, inertial number {:.2e}",
                b.name, b.x, b.y, b.reaction_x, b.reaction_y, b.inertial_number
            );
        }
        if let Some(n) = &summary.nscd {
            eprintln!(
                "  NLGS: {} sweeps, {:.3e} contact-iterations ({:.3e}/s)",
                n.sweeps, n.contact_iterations as f64, n.contact_iterations_per_second
            );
            if let Some(first) = n.first_unconverged_step {
                eprintln!(
                    "  warning: {} step(s) stopped at the NLGS iteration cap without reaching the tolerance (first at step {first}); see /nscd",
                    n.unconverged_steps
                );
            }
        }
        if let Some(b) = &summary.indentation {
            eprintln!(
                "  indentation: max force {:.4e} N, adhesive force {:.4e} N, max displacement {:.4e} m, {} particles transferred to the bead",
                b.max_force, b.adhesive_force, b.max_displacement, b.transferred_particles
            );
            if let (Some(d90), Some(depth)) = (b.irreversible_depth_90, b.coating_depth) {
                eprintln!(
                    "  90 % of the coating's displacement since the first contact lies within {d90:.4e} m of its top ({:.0} % of its depth {depth:.4e} m)",
                    100.0 * d90 / depth
                );
            }
            if let Some(w) = b.work_of_adhesion {
                eprintln!(
                    "  the bead–coating cohesive law implies a work of adhesion W = N_c F_c / (2π R) = {w:.4e} J/m² (Derjaguin, the MoS2 study's Eq. 1)"
                );
            }
        }
        for c in summary.cycles.iter().flatten() {
            eprintln!(
                "  wear cycle {}: COF {:.3} (force ratio), {:.3} (energy), new cracks {} + {} (tension + shear), wear depth {:.3e} m, debris {}, numerical damping {:.1} % of friction",
                c.cycle,
                c.cof_force_ratio,
                c.cof_energy,
                c.new_cracks_tensile,
                c.new_cracks_shear,
                c.wear_depth_max,
                c.debris_particles,
                100.0 * c.numerical_share
            );
            if c.numerical_flag {
                eprintln!(
                    "  warning: in cycle {} local (numerical) damping dissipated more than {:.0} % of the frictional dissipation: that cycle's energy COF rests on a numerical term; read its force-ratio COF",
                    c.cycle,
                    100.0 * tribodem_solvers::measure::wear::NUMERICAL_SHARE_LIMIT
                );
            }
        }
        if let Some(p) = &summary.recording {
            eprintln!("recording: {p}");
        }
    }
    if let Err(e) = finish {
        let kept = out.as_deref().map(tribodem_io::atomic::partial_path);
        let kept = kept.filter(|p| p.exists()).map_or(String::new(), |p| {
            format!(
                "; what was written is in {} (readable to its last complete chunk)",
                p.display()
            )
        });
        anyhow::bail!("the recording could not be completed: {e}{kept}");
    }
    if let Some(dir) = &args.report {
        match &out {
            Some(path) => {
                crate::report::write_report(path, &summary, dir)?;
                if !args.quiet {
                    eprintln!("report: {}", dir.join("index.html").display());
                }
            }
            None => {
                eprintln!("warning: --report needs a recording; none was written (--no-record)")
            }
        }
    }
    if let Some(signal) = &summary.interrupted {
        eprintln!(
            "interrupted by {signal} at step {}: the recording{} is complete up to that step",
            clock.step,
            summary
                .recording
                .as_ref()
                .map_or(String::new(), |p| format!(" {p}"))
        );
        return Ok(crate::interrupt::exit_code());
    }
    if let Some(d) = diagnosis {
        eprintln!("error: the run stopped: {d}");
        if let Some(p) = &summary.recording {
            eprintln!("the recording {p} is valid up to the last good step");
        }
        return Ok(ExitCode::from(3));
    }
    Ok(ExitCode::SUCCESS)
}
