//! The pictures' inputs read from a recording, in the library: a recording with three bonded
//! discs (bonds 0–1 and 1–2) whose second bond breaks at t = 1 s gives no crack and no
//! debris before the break, and after it one crack at the bond's centre, one diameter long,
//! and the third disc as debris (bonded once, no longer in the largest bonded cluster).

use tribodem_io::channels::{BondBreakRecord, BondList};
use tribodem_io::{RecordingMetadata, RecordingWriter, WriterOptions};
use tribodem_render::recording::{cracks, debris};

#[test]
fn cracks_and_debris_follow_the_recorded_breaks() {
    let path = std::env::temp_dir().join(format!("tribodem-render-{}.mcap", std::process::id()));
    let mut w = RecordingWriter::create(
        &path,
        &RecordingMetadata::default(),
        WriterOptions::default(),
    )
    .unwrap();
    let list = BondList {
        a: vec![0, 1],
        b: vec![1, 2],
    };
    let brk = BondBreakRecord {
        a: 1,
        b: 2,
        bond: 1,
        crack_angle: 0.0,
        energy: 1e-12,
        mode: "tension".into(),
        step: 10,
        time: 1.0,
        x: 2.0,
        y: 0.5,
    };
    w.add_channel(BondList::TOPIC, BondList::SCHEMA, "{}")
        .unwrap();
    w.write(BondList::TOPIC, 0.0, &serde_json::to_vec(&list).unwrap())
        .unwrap();
    w.add_channel(BondBreakRecord::TOPIC, BondBreakRecord::SCHEMA, "{}")
        .unwrap();
    w.write(
        BondBreakRecord::TOPIC,
        1.0,
        &serde_json::to_vec(&brk).unwrap(),
    )
    .unwrap();
    w.finish().unwrap();
    let rec = tribodem_io::read(&path).unwrap();
    std::fs::remove_file(&path).ok();

    assert!(cracks(&rec, 0.5, 1.0).is_empty());
    assert_eq!(debris(&rec, 0.5, 3), vec![false; 3]);
    let c = cracks(&rec, 2.0, 1.0);
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].a, c[0].b), ((1.5, 0.5), (2.5, 0.5)));
    assert_eq!(debris(&rec, 2.0, 3), vec![false, false, true]);
}
