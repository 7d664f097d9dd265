//! Every case of the suite is described in the repository's own docs/VALIDATION.md, so that a
//! fresh clone has the document the code cites.

#[test]
fn every_case_id_is_described_in_docs_validation_md() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/VALIDATION.md");
    let doc = std::fs::read_to_string(path).expect("docs/VALIDATION.md is in the repository");
    let missing: Vec<&str> = tribodem_validation::all_cases()
        .iter()
        .map(|c| c.id)
        .filter(|id| !doc.contains(&format!("**{id}**")))
        .collect();
    assert!(
        missing.is_empty(),
        "cases without a description in docs/VALIDATION.md (regenerate §1 with bench/validation_doc.py): {missing:?}"
    );
}
