//! Mutations of a case file, decoded from bytes: the generator shared by the property
//! tests (random bytes from proptest) and the `case` fuzz target (coverage-guided bytes
//! from libFuzzer, `fuzz/fuzz_targets/case.rs` includes this file).
//!
//! Every three bytes are one [`Op`] on one line of the case text: scale the number on it
//! by a power of ten from 1e-300 to 1e300, negate it, replace it by NaN, inf, 0 or a huge
//! integer, delete or duplicate the line, give the key a wrong type, replace an array by
//! a huge or an empty one, or insert garbage.

/// One mutation of line `line` (taken modulo the number of lines).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// Multiply the first number of the line by `10^e`, `e` in −300..=300.
    Scale { line: usize, e: i32 },
    /// Replace the value by a special one (NaN, ±inf, 0, −1, 2^63 − 1, 1.8e308, "x").
    Special { line: usize, which: u8 },
    /// Remove the line.
    Delete { line: usize },
    /// Repeat the line.
    Duplicate { line: usize },
    /// Replace an array value by `len` copies of its first element (or an empty one).
    Array { line: usize, len: usize },
    /// Insert a line of garbage.
    Garbage { line: usize, seed: u8 },
    /// Move the line to another place (unsorted tables, keys in the wrong section).
    Swap { line: usize, other: usize },
}

impl Op {
    /// The mutation three bytes stand for.
    pub fn from_bytes(b: [u8; 3]) -> Op {
        let line = b[1] as usize;
        match b[0] % 7 {
            0 => Op::Scale {
                line,
                e: i32::from(b[2] as i8) * 300 / 127,
            },
            1 => Op::Special { line, which: b[2] },
            2 => Op::Delete { line },
            3 => Op::Duplicate { line },
            4 => Op::Array {
                line,
                // up to 2^16 elements: big tables without an unbounded input
                len: if b[2] == 0 { 0 } else { 1usize << (b[2] % 17) },
            },
            5 => Op::Garbage { line, seed: b[2] },
            _ => Op::Swap {
                line,
                other: b[2] as usize,
            },
        }
    }

    /// The mutations of a byte string, three bytes each (at most 16).
    pub fn list(bytes: &[u8]) -> Vec<Op> {
        bytes
            .chunks_exact(3)
            .take(16)
            .map(|c| Op::from_bytes([c[0], c[1], c[2]]))
            .collect()
    }
}

const SPECIALS: [&str; 8] = [
    "nan",
    "inf",
    "-inf",
    "0",
    "-1",
    "9223372036854775807",
    "1.8e308",
    "\"x\"",
];

const GARBAGE: [&str; 8] = [
    "[[pair]]",
    "= 1",
    "[mesh.stiffness]",
    "x = [1, \"a\"]",
    "order = \"auto\"",
    "\"unterminated",
    "[solver]\norder = 3",
    "kind = \"table\"",
];

/// `text` with `ops` applied in order.
pub fn apply(text: &str, ops: &[Op]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for op in ops {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let n = lines.len();
        match *op {
            Op::Scale { line, e } => {
                let l = &mut lines[line % n];
                if let Some((k, v)) = l.split_once('=') {
                    let scaled = v
                        .trim()
                        .trim_start_matches('[')
                        .split([',', ']', ' ', '#'])
                        .next()
                        .and_then(|x| x.parse::<f64>().ok())
                        .map(|x| x * 10f64.powi(e));
                    if let Some(x) = scaled {
                        *l = format!("{k}= {x:e}");
                    }
                }
            }
            Op::Special { line, which } => {
                let l = &mut lines[line % n];
                if let Some((k, _)) = l.split_once('=') {
                    *l = format!("{k}= {}", SPECIALS[which as usize % SPECIALS.len()]);
                }
            }
            Op::Delete { line } => {
                lines.remove(line % n);
            }
            Op::Duplicate { line } => {
                let l = lines[line % n].clone();
                lines.insert(line % n, l);
            }
            Op::Array { line, len } => {
                let l = &mut lines[line % n];
                if let Some((k, v)) = l.split_once('=')
                    && v.trim_start().starts_with('[')
                {
                    let first = v
                        .trim()
                        .trim_start_matches('[')
                        .split([',', ']'])
                        .next()
                        .unwrap_or("0")
                        .trim()
                        .to_string();
                    let items = vec![first; len];
                    *l = format!("{k}= [{}]", items.join(","));
                }
            }
            Op::Garbage { line, seed } => {
                lines.insert(line % n, GARBAGE[seed as usize % GARBAGE.len()].to_string());
            }
            Op::Swap { line, other } => {
                lines.swap(line % n, other % n);
            }
        }
    }
    lines.join("\n")
}
