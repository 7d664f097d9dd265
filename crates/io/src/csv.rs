//! Channel export to CSV: each JSON message becomes a row, nested numbers become
//! `a.b` columns.

use crate::read::RecordedMessage;
use std::collections::BTreeMap;

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, String>) {
    match v {
        serde_json::Value::Object(map) => {
            for (k, x) in map {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        serde_json::Value::Number(n) => {
            out.insert(prefix.to_owned(), n.to_string());
        }
        serde_json::Value::Bool(b) => {
            out.insert(prefix.to_owned(), (*b as u8).to_string());
        }
        serde_json::Value::String(s) if s.len() < 64 => {
            out.insert(prefix.to_owned(), s.clone());
        }
        _ => {}
    }
}

/// CSV text of a JSON channel; columns are the union of the flattened keys.
pub fn channel_to_csv<'a>(messages: impl Iterator<Item = &'a RecordedMessage>) -> String {
    let rows: Vec<BTreeMap<String, String>> = messages
        .filter_map(|m| serde_json::from_slice::<serde_json::Value>(&m.data).ok())
        .map(|v| {
            let mut row = BTreeMap::new();
            flatten("", &v, &mut row);
            row
        })
        .collect();
    let mut columns: Vec<String> = Vec::new();
    for row in &rows {
        for k in row.keys() {
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
    }
    // time and step first, then the rest in first-seen order
    columns.sort_by_key(|c| match c.as_str() {
        "step" => 0,
        "time" => 1,
        _ => 2,
    });
    let mut text = columns.join(",");
    text.push('\n');
    for row in rows {
        let line: Vec<&str> = columns
            .iter()
            .map(|c| row.get(c).map(String::as_str).unwrap_or(""))
            .collect();
        text.push_str(&line.join(","));
        text.push('\n');
    }
    text
}
