//! Issue 29: property tests (proptest, a bounded number of cases so that CI's time is
//! bounded) over the three readers of user input: the scenario parser, the lab CSV reader
//! and the recording reader. None may panic, whatever the bytes.

use proptest::prelude::*;
use std::path::Path;

fn default_scenario() -> &'static str {
    tribodem_scenarios::bundled("default").unwrap()
}

fn sample_csv() -> String {
    let mut t = String::from("time_s,depth_m,force_N\n");
    for k in 0..80 {
        let x = k as f64 * 1e-9;
        t.push_str(&format!(
            "{},{x:e},{:e}\n",
            k as f64 * 0.01,
            1e3 * x.powf(1.5)
        ));
    }
    t
}

fn sample_recording() -> Vec<u8> {
    static BYTES: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    BYTES
        .get_or_init(|| {
            let dir = std::env::temp_dir().join(format!("tribodem-fuzz-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join("r.mcap");
            let meta = tribodem_io::RecordingMetadata {
                scenario: default_scenario().into(),
                ..Default::default()
            };
            let mut w = tribodem_io::RecordingWriter::create(
                &path,
                &meta,
                tribodem_io::WriterOptions {
                    chunk_size: 2048,
                    compress: true,
                },
            )
            .unwrap();
            for s in 0..60u64 {
                let rows = vec![[s as f64; 13]; 8];
                w.write_frame(&tribodem_io::ParticleFrame {
                    step: s,
                    time: s as f64 * 1e-6,
                    rows,
                })
                .unwrap();
            }
            w.finish().unwrap();
            std::fs::read(&path).unwrap()
        })
        .clone()
}

/// `n` single-byte edits of `text` at positions and values drawn by proptest.
fn edited(text: &[u8], edits: &[(usize, u8)]) -> Vec<u8> {
    let mut b = text.to_vec();
    for &(at, v) in edits {
        let n = b.len();
        b[at % n] = v;
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn scenario_parser_never_panics_on_any_text(text in ".{0,400}") {
        let _ = tribodem_scenarios::parse(&text, "fuzz.ron");
    }

    #[test]
    fn scenario_parser_never_panics_on_edited_scenarios(
        edits in proptest::collection::vec((any::<usize>(), 32u8..127), 1..8)
    ) {
        let b = edited(default_scenario().as_bytes(), &edits);
        let text = String::from_utf8_lossy(&b);
        if let Ok(s) = tribodem_scenarios::parse(&text, "fuzz.ron") {
            // the particle-count check runs on whatever was parsed, before any allocation
            let _ = tribodem_scenarios::limits::check_particle_count(&s, Some(1e9));
        }
    }

    #[test]
    fn csv_reader_never_panics(text in "[-0-9a-z_,.e\\n\\r \u{feff}]{0,600}") {
        if let Ok(s) = tribodem_diagnose::samples::parse_csv(&text, Path::new("fuzz.csv")) {
            let _ = s.check(Path::new("fuzz.csv"), &["time_s"], &[("time_s", 1e9)]);
        }
    }

    #[test]
    fn csv_reader_never_panics_on_edited_recordings(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..12)
    ) {
        let b = edited(sample_csv().as_bytes(), &edits);
        let _ = tribodem_diagnose::samples::parse_csv(&String::from_utf8_lossy(&b), Path::new("fuzz.csv"));
    }

    #[test]
    fn recording_reader_never_panics_on_edited_recordings(
        edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..12)
    ) {
        let b = edited(&sample_recording(), &edits);
        if let Ok(rec) = tribodem_io::read::read_bytes(&b) {
            for m in rec.topic("/particles") {
                let _ = tribodem_io::ParticleFrame::from_json(&m.data);
            }
        }
    }

    #[test]
    fn recording_reader_never_panics_on_a_cut_recording(cut in any::<usize>()) {
        let b = sample_recording();
        let _ = tribodem_io::read::read_bytes(&b[..cut % b.len()]);
    }
}
