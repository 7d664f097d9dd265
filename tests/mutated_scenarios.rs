//! Bad input never panics: every bundled scenario, mutated hundreds of ways (numbers replaced
//! by zero, negatives, NaN, infinities, huge values; lines deleted or duplicated; the file cut),
//! either is refused with an error or builds and runs a few steps — without a panic.

use std::panic::{catch_unwind, AssertUnwindSafe};
use tribodem_scenarios::{build, parse, BuildOptions, BUNDLED};

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 33
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Byte ranges of the numeric literals in the text.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let s = i;
            while i < b.len()
                && (b[i].is_ascii_alphanumeric()
                    || b[i] == b'.'
                    || b[i] == b'-' && (b[i - 1] == b'e'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn mutate(text: &str, rng: &mut Lcg) -> String {
    const VALUES: [&str; 9] = [
        "0", "-1.0", "0.0", "NaN", "inf", "-inf", "1e308", "1e-300", "0.5",
    ];
    match rng.below(4) {
        0 | 1 => {
            let nums = numbers(text);
            let (s, e) = nums[rng.below(nums.len())];
            format!(
                "{}{}{}",
                &text[..s],
                VALUES[rng.below(VALUES.len())],
                &text[e..]
            )
        }
        2 => {
            let lines: Vec<&str> = text.lines().collect();
            let k = rng.below(lines.len());
            let mut out: Vec<&str> = lines.clone();
            if rng.below(2) == 0 {
                out.remove(k);
            } else {
                out.insert(k, lines[k]);
            }
            out.join("\n")
        }
        _ => {
            let mut cut = rng.below(text.len());
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
    }
}

#[test]
fn issue_mutated_scenarios_never_panic() {
    let mut rng = Lcg(20261214);
    let mut refused = 0;
    let mut ran = 0;
    for (name, text) in BUNDLED {
        let rounds = match *name {
            "settle2d" | "mos2-indent-reduced" => 10,
            _ => 60,
        };
        for _ in 0..rounds {
            let mutated = mutate(text, &mut rng);
            let result = catch_unwind(AssertUnwindSafe(|| {
                let Ok(s) = parse(&mutated, name) else {
                    return false;
                };
                let options = BuildOptions {
                    file: name.to_string(),
                    threads: 1,
                    steps: Some(3),
                    ..Default::default()
                };
                let Ok(mut e) = build(&s, options) else {
                    return false;
                };
                e.simulation.run(3, |_| {});
                true
            }));
            match result {
                Ok(true) => ran += 1,
                Ok(false) => refused += 1,
                Err(_) => panic!("{name}: a mutated scenario panicked:\n{mutated}"),
            }
        }
    }
    assert!(refused > 50 && ran > 20, "refused {refused}, ran {ran}");
}
