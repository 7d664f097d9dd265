//! Issue 29: nothing a user types or a disk does may crash the tool, hang it, destroy a
//! file or give a confident wrong answer. One test per item of the issue.

mod common;
use common::*;
use std::path::Path;
use std::process::{Command, Stdio};

/// A small scenario that runs in a fraction of a second: one disc on a floor.
const SMALL: &str = r#"Scenario(
    name: "small",
    shape: disc(thickness: 0.01),
    time_step: 1e-6,
    skin: 1e-4,
    materials: [
        (name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0),
        (name: "w", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0, rigid: true),
    ],
    laws: [
        (pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),
        (pair: ("a", "w"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),
    ],
    particles: [single(position: (0.0, 0.02), radius: 0.01, material: "a", velocity: (0.0, -1.0))],
    walls: [(name: "floor", shape: half_plane(point: (0.0, 0.0), normal: (0.0, 1.0)), material: "w")],
    stages: [(name: "run", steps: 2000)],
    recording: (state_interval: 100),
)"#;

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn no_panic(o: &std::process::Output) -> String {
    let t = text(o);
    assert!(!t.contains("panicked"), "panicked:\n{t}");
    t
}

#[test]
fn stdout_closed_by_head_exits_quietly() {
    let dir = scratch("pipe");
    let scenario = write(&dir, "s.ron", SMALL);
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    // a reader that closes the pipe at once
    let mut child = Command::new(bin())
        .args(["inspect", rec.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.status.success(), "{err}");
}

#[test]
fn stdout_on_a_full_disk_fails_with_the_cause() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: no /dev/full");
        return;
    }
    let dir = scratch("full");
    let scenario = write(&dir, "s.ron", SMALL);
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    fails_on_a_full_stdout(&["inspect".as_ref(), rec.as_os_str()]);
}

/// Run the binary with its standard output on /dev/full: it must fail with exit 2 and the
/// cause, without a panic.
fn fails_on_a_full_stdout(args: &[&std::ffi::OsStr]) {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(bin())
        .args(args)
        .stdout(full)
        .output()
        .unwrap();
    let err = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
}

#[test]
fn a_refused_run_leaves_an_existing_output_untouched() {
    let dir = scratch("refused");
    let bad = write(
        &dir,
        "bad.ron",
        &SMALL.replace("time_step: 1e-6", "time_step: 1.0"),
    );
    let out = write(&dir, "keep.mcap", "precious");
    let o = run_to(&bad, &out);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
    assert!(!dir.join("keep.mcap.partial").exists());
}

#[test]
fn outputs_that_name_an_input_are_refused() {
    let dir = scratch("same");
    let scenario = write(&dir, "s.ron", SMALL);
    let s = scenario.to_str().unwrap();
    let o = run_to(&scenario, &scenario);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("is the scenario"), "{t}");
    assert_eq!(std::fs::read_to_string(&scenario).unwrap(), SMALL);
    let out = dir.join("r.mcap");
    let o = tribodem(&[
        "run",
        s,
        "--out",
        out.to_str().unwrap(),
        "--json",
        out.to_str().unwrap(),
        "-q",
    ]);
    let t = no_panic(&o);
    assert!(t.contains("both name"), "{t}");
    let o = tribodem(&[
        "run",
        s,
        "--no-record",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(no_panic(&o).contains("contradict"));
    // replay --from onto its own source
    record(&scenario, &out);
    let before = std::fs::read(&out).unwrap();
    let o = tribodem(&[
        "replay",
        out.to_str().unwrap(),
        "--from",
        "100",
        "--out",
        out.to_str().unwrap(),
    ]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("is the recording"), "{t}");
    assert_eq!(std::fs::read(&out).unwrap(), before);
}

#[test]
fn scenario_names_cannot_escape_the_current_folder() {
    let dir = scratch("names");
    for (name, file) in [
        ("../../x", "______x.mcap"),
        ("/abs/y", "_abs_y.mcap"),
        ("", "run.mcap"),
        ("wear 0.1 m/s", "wear_0.1_m_s.mcap"),
    ] {
        let scenario = write(
            &dir,
            "s.ron",
            &SMALL.replace("name: \"small\"", &format!("name: {name:?}")),
        );
        let o = Command::new(bin())
            .args(["run", scenario.to_str().unwrap(), "-q", "--steps", "10"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let t = no_panic(&o);
        assert!(o.status.success(), "{name}: {t}");
        assert!(dir.join(file).exists(), "{name}: expected {file}");
    }
}

#[test]
fn sigint_and_sigterm_finish_the_recording_and_the_summary() {
    let dir = scratch("signals");
    // a disc bouncing under gravity for ever (no damping): it stays in its domain
    let long = SMALL
        .replace("steps: 2000", "steps: 50000000")
        .replace("velocity: (0.0, -1.0)", "velocity: (0.0, 0.0)")
        .replace("skin: 1e-4,", "skin: 1e-4,\n    gravity: (0.0, -9.81),");
    let scenario = write(&dir, "long.ron", &long);
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let out = dir.join(format!("{signal}.mcap"));
        let json = dir.join(format!("{signal}.json"));
        let child = Command::new(bin())
            .args([
                "run",
                scenario.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .args(["--json", json.to_str().unwrap(), "-q"])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // the handlers are installed once the experiment is built, after its recording is
        // created: wait for that file, then give the run time to be stepping
        let partial = tribodem_io::atomic::partial_path(&out);
        let start = std::time::Instant::now();
        while !partial.exists() {
            assert!(start.elapsed().as_secs() < 60, "the run never started");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        std::thread::sleep(std::time::Duration::from_millis(1000));
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(code), "{signal}: {err}");
        assert!(
            err.contains(&format!("interrupted by SIG{signal}")),
            "{err}"
        );
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(summary["interrupted"], format!("SIG{signal}"));
        assert_eq!(summary["completed"], false);
        let rec = tribodem_io::read(&out).unwrap();
        assert!(rec.is_complete(), "{signal}: {:?}", rec.status);
        if python_mcap() {
            let check = Command::new("python3")
                .args(["-c", "import sys\nfrom mcap.reader import make_reader\nr = make_reader(open(sys.argv[1], 'rb'))\nprint(sum(1 for _ in r.iter_messages()))"])
                .arg(&out)
                .output()
                .unwrap();
            assert!(
                check.status.success(),
                "{}",
                String::from_utf8_lossy(&check.stderr)
            );
            let n: usize = String::from_utf8_lossy(&check.stdout)
                .trim()
                .parse()
                .unwrap();
            assert_eq!(n, rec.messages.len());
        } else {
            eprintln!("skipped the Python mcap check: the package is not installed");
        }
    }
}

#[test]
fn a_truncated_run_is_resumed_to_its_end() {
    let dir = scratch("resume");
    let scenario = write(&dir, "s.ron", SMALL);
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    let bytes = std::fs::read(&rec).unwrap();
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let out = dir.join("resumed.mcap");
    let o = tribodem(&[
        "replay",
        cut.to_str().unwrap(),
        "--from",
        "1000000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("2000 steps"), "{t}");
    let o = tribodem(&[
        "replay",
        cut.to_str().unwrap(),
        "--from",
        "2000",
        "--out",
        out.to_str().unwrap(),
    ]);
    let t = no_panic(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("ran to step 2000"), "{t}");
}

#[test]
fn a_corrupt_recording_is_read_around_the_damage() {
    let dir = scratch("corrupt");
    let scenario = write(
        &dir,
        "s.ron",
        &SMALL.replace("state_interval: 100", "state_interval: 1"),
    );
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    let intact = tribodem_io::read(&rec).unwrap();
    let mut bytes = std::fs::read(&rec).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0x10;
    let bad = dir.join("bad.mcap");
    std::fs::write(&bad, &bytes).unwrap();
    let damaged = tribodem_io::read(&bad).unwrap();
    assert_eq!(damaged.skipped().len(), 1, "{:?}", damaged.status);
    assert!(!damaged.messages.is_empty() && damaged.messages.len() < intact.messages.len());
    let frames = dir.join("frames");
    let plot = dir.join("plot.svg");
    let (bad_s, frames_s, plot_s) = (
        bad.to_str().unwrap(),
        frames.to_str().unwrap(),
        plot.to_str().unwrap(),
    );
    for cmd in [
        vec!["inspect", bad_s],
        vec!["replay", bad_s],
        vec!["render", bad_s, "--every", "500", "--out", frames_s],
        vec!["plot", bad_s, "/scalars:kinetic_energy", "--out", plot_s],
    ] {
        let args = cmd.clone();
        let o = tribodem(&args);
        let t = no_panic(&o);
        assert!(o.status.success(), "{cmd:?}: {t}");
    }
}

#[test]
fn resource_limits_are_checked_before_allocating() {
    let dir = scratch("limits");
    let huge = SMALL.replace(
        "particles: [single(position: (0.0, 0.02), radius: 0.01, material: \"a\", velocity: (0.0, -1.0))]",
        "particles: [jittered_lattice(origin: (0.0, 0.1), columns: 4294967295, rows: 4294967295, spacing: 0.03, diameter: (0.01, 0.02), material: \"a\")]",
    );
    let s = write(&dir, "huge.ron", &huge);
    let o = tribodem(&["run", s.to_str().unwrap(), "--no-record", "-q"]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("limit"), "{t}");
    let s = write(&dir, "s.ron", SMALL);
    let o = tribodem(&[
        "run",
        s.to_str().unwrap(),
        "--no-record",
        "-q",
        "--threads",
        "100000",
    ]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("core"), "{t}");
    let rec = dir.join("r.mcap");
    record(&s, &rec);
    for (width, needle) in [("0", "too narrow"), ("100000", "too wide")] {
        let o = tribodem(&[
            "render",
            rec.to_str().unwrap(),
            "--width",
            width,
            "--out",
            dir.join("f").to_str().unwrap(),
        ]);
        let t = no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{t}");
        assert!(t.contains(needle), "{width}: {t}");
    }
    let o = tribodem(&["render", rec.to_str().unwrap(), "--every", "0"]);
    assert!(no_panic(&o).contains("--every 0"));
}

/// Run a scenario text that must be refused; its message must hold every needle.
fn refused_scenario(name: &str, text: &str, needles: &[&str]) {
    let dir = scratch(name);
    let file = write(&dir, &format!("{name}.ron"), text);
    let o = tribodem(&["run", file.to_str().unwrap(), "--no-record", "-q"]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{name} was not refused:\n{t}");
    for n in needles {
        assert!(t.contains(n), "{name}: message lacks `{n}`:\n{t}");
    }
}

const BODY: &str =
    r#"(name: "b", position: (0.05, 0.02), radius: 0.005, material: "a", drive: fixed)"#;

fn with_bodies(bodies: &[&str]) -> String {
    SMALL.replace(
        "stages:",
        &format!("bodies: [{}],\n    stages:", bodies.join(", ")),
    )
}

#[test]
fn load_time_checks_name_the_field() {
    let path = BODY.replace(
        "drive: fixed",
        "drive: path(points: [(0.1, (0.0, 0.0)), (0.05, (0.0, 0.01))])",
    );
    refused_scenario("path", &with_bodies(&[&path]), &["points[1].0", "increase"]);
    let nan = BODY.replace("drive: fixed", "drive: velocity(velocity: (NaN, 0.0))");
    refused_scenario(
        "nan-velocity",
        &with_bodies(&[&nan]),
        &["velocity", "finite"],
    );
    let inf = BODY.replace("drive: fixed", "drive: force(force: (0.0, inf))");
    refused_scenario("inf-force", &with_bodies(&[&inf]), &["force", "finite"]);
    refused_scenario(
        "twins",
        &with_bodies(&[BODY, BODY]),
        &["bodies[0]", "bodies[1]", "`b`"],
    );
    let law = r#"(pair: ("a", "a"), law: composed(normal: hooke(stiffness: 1e4), damping: none, tangential: none, rolling: none)),"#;
    let twice = SMALL.replacen(law, &format!("{law}\n        {law}"), 1);
    refused_scenario("two-laws", &twice, &["laws[0]", "laws[1]", "keep one"]);
    refused_scenario(
        "domain",
        &SMALL.replace(
            "stages:",
            "domain: box(min: (1.0, 1.0), max: (0.0, 0.0)),\n    stages:",
        ),
        &["domain", "min < max"],
    );
    refused_scenario(
        "interval",
        &SMALL.replace("state_interval: 100", "state_interval: 0"),
        &["recording.state_interval", "≥ 1"],
    );
    // a floor through the disc's centre
    refused_scenario(
        "wall-through",
        &SMALL.replace(
            "half_plane(point: (0.0, 0.0)",
            "half_plane(point: (0.0, 0.025)",
        ),
        &["wall `floor`", "particle 0"],
    );
}

#[test]
fn lab_case_environment_is_checked() {
    let case = |rh: f64, t: f64| {
        format!(
            r#"(name: "x", experiment: Indentation(indenter_radius: 2e-6, max_depth: 4e-8, speed: 1e-8),
            probe: (material: "diamond", youngs_modulus: 1.14e12, poisson_ratio: 0.07),
            sample: (material: "s", youngs_modulus: 6e10, poisson_ratio: 0.25),
            environment: (relative_humidity: {rh:?}, temperature: {t:?}), baseline: "hertz", data: "r.csv")"#
        )
    };
    let p = Path::new("case.ron");
    assert!(tribodem_diagnose::Case::parse(&case(0.3, 296.0), p).is_ok());
    let e = tribodem_diagnose::Case::parse(&case(7.0, 296.0), p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("relative_humidity") && e.contains("[0, 1]"),
        "{e}"
    );
    let e = tribodem_diagnose::Case::parse(&case(0.3, -5.0), p)
        .unwrap_err()
        .to_string();
    assert!(e.contains("temperature") && e.contains("K"), "{e}");
}

#[test]
fn commands_with_nothing_to_do_say_so() {
    for (args, needle) in [
        (vec!["validate", "--only", "NOSUCH"], "no validation case"),
        (vec!["diagnose-bench", "--count", "0"], "--count 0"),
    ] {
        let o = tribodem(&args);
        let t = no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {t}");
        assert!(t.contains(needle), "{args:?}: {t}");
    }
}

#[test]
fn csv_quirks_are_read_or_refused_without_echoing_foreign_files() {
    let dir = scratch("csv");
    let text = "\u{feff}time_s,depth_m,force_N\n0,0,0\n";
    let s = tribodem_diagnose::samples::parse_csv(text, &dir.join("bom.csv")).unwrap();
    assert_eq!(s.names[0], "time_s");
    let e = tribodem_diagnose::samples::parse_csv(
        "root:x:0:0:root:/root:/bin/bash\n",
        &dir.join("x.csv"),
    )
    .unwrap_err();
    assert!(!e.contains("root:x"), "{e}");
    assert!(e.contains("not a header"), "{e}");
}

/// A small file system that fills up (a 256 kB tmpfs), unmounted when dropped; `None` where
/// it cannot be mounted (not root, or no mount in this container).
struct TinyDisk(std::path::PathBuf);

impl TinyDisk {
    fn mount(name: &str) -> Option<TinyDisk> {
        let dir = scratch(name).join("disk");
        std::fs::create_dir_all(&dir).ok()?;
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=256k", "tmpfs"])
            .arg(&dir)
            .stderr(Stdio::null())
            .status()
            .ok()?
            .success();
        ok.then_some(TinyDisk(dir))
    }
}

impl Drop for TinyDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_names_its_cause_and_keeps_what_was_written() {
    let Some(disk) = TinyDisk::mount("enospc") else {
        eprintln!("skipped: a small tmpfs cannot be mounted here (needs root)");
        return;
    };
    let dir = scratch("enospc-in");
    let scenario = write(
        &dir,
        "s.ron",
        &SMALL
            .replace("state_interval: 100", "state_interval: 1")
            .replace("steps: 2000", "steps: 200000"),
    );
    let out = disk.0.join("r.mcap");
    let o = tribodem(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let t = no_panic(&o);
    assert_ne!(o.status.code(), Some(0), "{t}");
    assert!(t.contains("No space left on device"), "{t}");
    assert!(!t.contains("after a write method failed"), "{t}");
    let partial = tribodem_io::atomic::partial_path(&out);
    assert!(t.contains(partial.to_str().unwrap()), "{t}");
    let rec = tribodem_io::read(&partial).unwrap();
    assert!(!rec.messages.is_empty());
    let o = tribodem(&["inspect", partial.to_str().unwrap()]);
    let t = no_panic(&o);
    assert!(o.status.success(), "{t}");
    assert!(!t.contains("18446744073709551615"), "{t}");
    // a JSON output onto the full disk: an error with the cause, no half-written file
    let json = disk.0.join("s.json");
    let o = tribodem(&[
        "run",
        scenario.to_str().unwrap(),
        "--no-record",
        "--steps",
        "10",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("No space left on device"), "{t}");
    assert!(!json.exists() && !tribodem_io::atomic::partial_path(&json).exists());
}

/// Energy held by an initial overlap (allowed up to half a radius) and released by the run
/// is energy from nothing for the budget: the summary says so instead of a clean bill.
#[test]
fn energy_from_an_overlapping_start_is_flagged() {
    let dir = scratch("overlap-energy");
    let overlapping = SMALL.replace(
        "particles: [single(position: (0.0, 0.02), radius: 0.01, material: \"a\", velocity: (0.0, -1.0))]",
        "particles: [single(position: (0.0, 0.05), radius: 0.01, material: \"a\"), single(position: (0.016, 0.05), radius: 0.01, material: \"a\")]",
    );
    let s = write(&dir, "s.ron", &overlapping);
    let json = dir.join("s.json");
    let o = tribodem(&[
        "run",
        s.to_str().unwrap(),
        "--no-record",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let t = no_panic(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("energy budget ends off balance"), "{t}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        summary["energy"]["balance_error"].as_f64().unwrap() > 0.5,
        "{summary}"
    );
    assert_eq!(summary["warnings"].as_array().map(Vec::len), Some(1));
    // a start with velocities but no overlap balances: the initial kinetic energy is the
    // budget's starting value, not an error
    let json2 = dir.join("moving.json");
    let s2 = write(&dir, "moving.ron", SMALL);
    let o = tribodem(&[
        "run",
        s2.to_str().unwrap(),
        "--no-record",
        "--json",
        json2.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json2).unwrap()).unwrap();
    assert!(
        summary["energy"]["balance_error"].as_f64().unwrap().abs() < 0.01,
        "{summary}"
    );
    assert!(summary.get("warnings").is_none(), "{summary}");
}

/// Copy a recording message by message, changing the messages `edit` is given (topic,
/// payload): a tampered file whose chunks are all valid.
fn rewrite(from: &Path, to: &Path, mut edit: impl FnMut(&str, &[u8]) -> Option<Vec<u8>>) {
    let rec = tribodem_io::read(from).unwrap();
    let m = &rec.metadata;
    let meta = tribodem_io::RecordingMetadata {
        scenario: m["scenario"].clone(),
        scenario_source: m["scenario_source"].clone(),
        tool_version: m["tool_version"].clone(),
        seed: m["seed"].parse().unwrap(),
        extra: [("steps".to_string(), m["steps"].clone())].into(),
    };
    let mut w = tribodem_io::RecordingWriter::create(to, &meta, Default::default()).unwrap();
    for (topic, schema) in &rec.channels {
        w.add_channel(topic, schema, "{}").unwrap();
    }
    for msg in &rec.messages {
        let data = edit(&msg.topic, &msg.data).unwrap_or_else(|| msg.data.clone());
        w.write(&msg.topic, msg.log_time as f64 * 1e-9, &data)
            .unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn verify_checks_every_channel() {
    let dir = scratch("verify");
    let scenario = write(&dir, "s.ron", SMALL);
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    let same = dir.join("same.mcap");
    rewrite(&rec, &same, |_, _| None);
    let o = tribodem(&["replay", same.to_str().unwrap(), "--verify"]);
    assert!(o.status.success(), "{}", text(&o));
    // one scalar changed in the middle of the run
    let mut k = 0;
    let tampered = dir.join("tampered.mcap");
    rewrite(&rec, &tampered, |topic, data| {
        (topic == "/scalars").then(|| {
            k += 1;
            if k == 1000 {
                let mut v: serde_json::Value = serde_json::from_slice(data).unwrap();
                v["tampered"] = serde_json::json!(1.0);
                serde_json::to_vec(&v).unwrap()
            } else {
                data.to_vec()
            }
        })
    });
    let o = tribodem(&["replay", tampered.to_str().unwrap(), "--verify"]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("/scalars") && t.contains("differs"), "{t}");
}

#[test]
fn undecodable_and_non_finite_frames_are_reported() {
    let dir = scratch("frames");
    let scenario = write(&dir, "s.ron", SMALL);
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    let mut k = 0;
    let bad = dir.join("bad.mcap");
    rewrite(&rec, &bad, |topic, data| {
        (topic == "/particles").then(|| {
            k += 1;
            match k {
                3 => b"{\"not\": \"a frame\"}".to_vec(),
                5 => {
                    let mut f = tribodem_io::ParticleFrame::from_json(data).unwrap();
                    f.rows[0][1] = f64::NAN;
                    f.to_json()
                }
                _ => data.to_vec(),
            }
        })
    });
    let o = tribodem(&["inspect", bad.to_str().unwrap()]);
    let t = no_panic(&o);
    assert!(t.contains("1 of") && t.contains("do not decode"), "{t}");
    let o = tribodem(&[
        "render",
        bad.to_str().unwrap(),
        "--every",
        "1",
        "--out",
        dir.join("f").to_str().unwrap(),
    ]);
    let t = no_panic(&o);
    assert!(o.status.success(), "{t}");
    assert!(t.contains("does not decode"), "{t}");
    assert!(t.contains("non-finite position"), "{t}");
}

#[test]
fn render_into_a_closed_pipe_still_renders_every_frame() {
    let dir = scratch("render-pipe");
    let scenario = write(&dir, "s.ron", SMALL);
    let rec = dir.join("r.mcap");
    record(&scenario, &rec);
    let frames = dir.join("f");
    let mut child = Command::new(bin())
        .args([
            "render",
            rec.to_str().unwrap(),
            "--every",
            "1",
            "--width",
            "300",
        ])
        .args(["--out", frames.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !err.contains("panicked"), "{err}");
    let expected = tribodem_io::read(&rec).unwrap().topic("/particles").count();
    assert_eq!(std::fs::read_dir(&frames).unwrap().count(), expected);
}

#[test]
fn diagnose_to_a_full_stdout_fails() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: no /dev/full");
        return;
    }
    let dir = scratch("diagnose-full");
    let o = tribodem(&[
        "diagnose-bench",
        "--count",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let case = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path().join("case.ron"))
        .find(|p| p.to_string_lossy().contains("indentation"))
        .unwrap();
    fails_on_a_full_stdout(&["diagnose".as_ref(), case.as_os_str()]);
}

#[test]
fn messages_are_readable() {
    // a 1e308 time step is written in scientific notation, not in 309 digits
    let dir = scratch("messages");
    let s = write(
        &dir,
        "s.ron",
        &SMALL.replace("time_step: 1e-6", "time_step: 1e308"),
    );
    let o = tribodem(&["run", s.to_str().unwrap(), "--no-record", "-q"]);
    let t = no_panic(&o);
    assert!(
        t.contains("1e308") && !t.contains("100000000000000000000"),
        "{t}"
    );
    // an OS error once
    let o = tribodem(&["inspect", dir.join("missing.mcap").to_str().unwrap()]);
    let t = no_panic(&o);
    assert_eq!(t.matches("No such file").count(), 1, "{t}");
    // a NaN generator origin is named
    let nan = SMALL.replace(
        "particles: [single(position: (0.0, 0.02), radius: 0.01, material: \"a\", velocity: (0.0, -1.0))]",
        "particles: [jittered_lattice(origin: (NaN, 0.1), columns: 2, rows: 2, spacing: 0.03, diameter: (0.01, 0.02), material: \"a\")]",
    );
    refused_scenario("nan-origin", &nan, &["particles[0].origin", "finite"]);
    // sweep with nothing to run
    let o = tribodem(&["sweep", s.to_str().unwrap(), "--cycles", "0"]);
    let t = no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains("--cycles 0"), "{t}");
}

#[test]
fn lab_recordings_beyond_the_sample_limit_are_refused() {
    let limit = tribodem_diagnose::samples::MAX_SAMPLES;
    let mut text = String::with_capacity(8 * (limit + 2));
    text.push_str("time_s,depth_m,force_N\n");
    for k in 0..=limit {
        text.push_str(&format!("{k},0,0\n"));
    }
    let e = tribodem_diagnose::samples::parse_csv(&text, Path::new("huge.csv")).unwrap_err();
    assert!(e.contains("more than 1000000 samples"), "{e}");
}
