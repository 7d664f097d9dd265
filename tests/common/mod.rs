//! Helpers for the workspace tests: run the `tribodem` binary, make scratch files.
#![allow(dead_code, reason = "each test binary uses a part of the helpers")]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Path of the built binary.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_tribodem"))
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tribodem-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Run the binary with arguments.
pub fn tribodem(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .output()
        .expect("the tribodem binary runs")
}

/// stdout + stderr as text.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Whether Python with the `mcap` package is available (the independent reader).
pub fn python_mcap() -> bool {
    Command::new("python3")
        .args(["-c", "import mcap"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Read a recording with Python's `mcap` and return "schema_names|message_count" or the error.
pub fn python_read(path: &std::path::Path) -> Result<String, String> {
    let script = r#"
import sys
from mcap.reader import NonSeekingReader
names = set(); n = 0
with open(sys.argv[1], "rb") as f:
    # the streaming reader: it needs no footer, so it also reads a truncated file
    r = NonSeekingReader(f)
    try:
        for schema, channel, message in r.iter_messages(log_time_order=False):
            n += 1
            if schema is not None: names.add(channel.topic + "=" + schema.name)
    except Exception as e:
        if n == 0: raise
        print("TRUNCATED:", type(e).__name__, file=sys.stderr)
print(",".join(sorted(names)) + "|" + str(n))
"#;
    let o = Command::new("python3")
        .args(["-c", script, path.to_str().unwrap()])
        .output()
        .map_err(|e| e.to_string())?;
    if o.status.success() {
        Ok(String::from_utf8_lossy(&o.stdout).trim().to_string())
    } else {
        Err(String::from_utf8_lossy(&o.stderr).to_string())
    }
}

/// `tribodem run SCENARIO --out OUT -q`.
pub fn run_to(scenario: &std::path::Path, out: &std::path::Path) -> Output {
    tribodem(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ])
}

/// `tribodem run SCENARIO --out OUT -q`, asserting that it succeeds.
pub fn record(scenario: &std::path::Path, out: &std::path::Path) {
    let o = run_to(scenario, out);
    assert!(o.status.success(), "{}", text(&o));
}

/// Particle frames of a recording by step.
pub fn frames_by_step(path: &std::path::Path) -> std::collections::BTreeMap<u64, Vec<[f64; 13]>> {
    let rec = tribodem_io::read(path).unwrap();
    rec.topic("/particles")
        .map(|m| tribodem_io::ParticleFrame::from_json(&m.data).unwrap())
        .map(|f| (f.step, f.rows))
        .collect()
}

/// Whether two recordings hold bit-identical particle frames at every step both have, from
/// `first` on; returns the steps compared.
pub fn same_frames_from(a: &std::path::Path, b: &std::path::Path, first: u64) -> Vec<u64> {
    let (a, b) = (frames_by_step(a), frames_by_step(b));
    let common: Vec<u64> = b
        .keys()
        .filter(|k| a.contains_key(k) && **k >= first)
        .copied()
        .collect();
    for step in &common {
        let same = a[step]
            .iter()
            .flatten()
            .zip(b[step].iter().flatten())
            .all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same, "frames differ at step {step}");
    }
    common
}
