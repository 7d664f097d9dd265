//! A folder of cases diagnosed one after the other, as AFM users measure maps and series:
//! every case is attempted, and one that fails (bad input, a degenerate recording, even a
//! panic in a fit) is recorded with its reason and never stops the others.

use crate::diagnosis::Diagnosis;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One case of a batch.
#[derive(Clone, Debug, Serialize)]
pub struct BatchEntry {
    /// The case file.
    pub case: PathBuf,
    /// The diagnosis, when there is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<Diagnosis>,
    /// Why there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Wall time of the case (s).
    pub seconds: f64,
}

/// A batch: its entries and how many cases named each set of mechanisms.
#[derive(Clone, Debug, Serialize)]
pub struct Batch {
    /// The cases in path order.
    pub entries: Vec<BatchEntry>,
    /// Mechanism set (`"baseline"` for none, `"a + b"`) → cases that named it.
    pub mechanism_counts: BTreeMap<String, usize>,
    /// Cases without a diagnosis.
    pub failed: usize,
}

/// The case files of a folder: `case.ron` in it or in any folder below it, and every other
/// `.ron` file directly in it, in path order.
pub fn case_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.file_name().is_some_and(|n| n == "case.ron")
                || (d == dir && path.extension().is_some_and(|e| e == "ron"))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

/// The name of a mechanism set as the summary counts it.
pub fn set_name(mechanisms: &[String]) -> String {
    if mechanisms.is_empty() {
        "baseline".into()
    } else {
        mechanisms.join(" + ")
    }
}

/// Diagnose every case, calling `each` after each one (for progress output).
pub fn diagnose_all(cases: &[PathBuf], mut each: impl FnMut(&BatchEntry)) -> Batch {
    let mut entries = Vec::with_capacity(cases.len());
    for case in cases {
        let start = std::time::Instant::now();
        let outcome = std::panic::catch_unwind(|| crate::diagnose_file(case));
        let (diagnosis, error) = match outcome {
            Ok(Ok(d)) => (Some(d), None),
            Ok(Err(e)) => (None, Some(e)),
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                (
                    None,
                    Some(format!(
                        "{}: internal error while diagnosing ({what}); please report it",
                        case.display()
                    )),
                )
            }
        };
        let entry = BatchEntry {
            case: case.clone(),
            diagnosis,
            error,
            seconds: start.elapsed().as_secs_f64(),
        };
        each(&entry);
        entries.push(entry);
    }
    let mut mechanism_counts = BTreeMap::new();
    for d in entries.iter().filter_map(|e| e.diagnosis.as_ref()) {
        *mechanism_counts.entry(set_name(&d.mechanisms)).or_insert(0) += 1;
    }
    let failed = entries.iter().filter(|e| e.diagnosis.is_none()).count();
    Batch {
        entries,
        mechanism_counts,
        failed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three generated cases and one broken one: the broken one is recorded with its
    /// reason, the others are diagnosed.
    #[test]
    fn one_failing_case_never_stops_the_batch() {
        let dir = std::env::temp_dir().join(format!("tribodem-batch-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for i in [1, 4] {
            let c = crate::synth::case(9, i);
            crate::synth::write(&c, &dir.join(&c.case.name)).unwrap();
        }
        std::fs::create_dir_all(dir.join("broken")).unwrap();
        std::fs::write(dir.join("broken").join("case.ron"), "(name: \"broken\"").unwrap();
        let cases = case_files(&dir).unwrap();
        assert_eq!(cases.len(), 3, "{cases:?}");
        let mut seen = 0;
        let batch = diagnose_all(&cases, |_| seen += 1);
        assert_eq!(seen, 3);
        assert_eq!(batch.failed, 1);
        let broken = batch
            .entries
            .iter()
            .find(|e| e.diagnosis.is_none())
            .unwrap();
        assert!(broken.case.ends_with("broken/case.ron"));
        assert!(broken.error.as_deref().unwrap().contains("case.ron"));
        assert_eq!(batch.mechanism_counts.values().sum::<usize>(), 2);
    }
}
