//! The fuzz harness the loaders' fuzz tests share (bt_core, sim_hal and the CLI's inputs):
//! proptest with a case count `FUZZ_CASES` can raise, and the executions counted.
//! Included by path (`#[path = ".../tests/support/fuzz.rs"] mod fuzz;`): test crates of
//! different packages cannot share a module otherwise.

use std::fmt::Debug;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestRunner};

/// Cases of a target: `default`, or `FUZZ_CASES` (divided by `divisor`) when it is set.
pub fn cases(default: u32, divisor: u32) -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse::<u32>().ok())
        .map_or(default, |n| (n / divisor).max(1))
}

/// Run `check` on `cases` inputs of `strategy`; a panic fails the test with the smallest
/// input that still panics. Prints the number of executions.
pub fn fuzz<S: Strategy>(name: &str, cases: u32, strategy: S, check: impl Fn(S::Value))
where
    S::Value: Debug,
{
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let runs = AtomicU64::new(0);
    let start = Instant::now();
    let result = runner.run(&strategy, |v| {
        runs.fetch_add(1, Ordering::Relaxed);
        check(v);
        Ok(())
    });
    let n = runs.load(Ordering::Relaxed);
    eprintln!("fuzz {name}: {n} executions in {:.1?}", start.elapsed());
    if let Err(e) = result {
        panic!("fuzz {name}: {e}");
    }
    assert!(
        n >= u64::from(cases),
        "fuzz {name}: {n} of {cases} cases ran"
    );
}

/// One edit: (operation, position, length, byte, another seed).
pub type Edit = (u8, usize, usize, u8, usize);

/// Between 1 and `max − 1` random edits for [`mutate`].
pub fn edits(max: usize) -> impl Strategy<Value = Vec<Edit>> {
    proptest::collection::vec(
        (
            proptest::prelude::any::<u8>(),
            proptest::prelude::any::<usize>(),
            proptest::prelude::any::<usize>(),
            proptest::prelude::any::<u8>(),
            proptest::prelude::any::<usize>(),
        ),
        1..max,
    )
}

/// Edits of a file: delete, duplicate or overwrite a span, flip a bit, insert a token, cut
/// it short, or splice in part of another seed.
pub fn mutate(seeds: &[&[u8]], base: usize, edits: &[Edit], tokens: &[&[u8]]) -> Vec<u8> {
    let mut b = seeds[base % seeds.len()].to_vec();
    for &(op, pos, len, byte, other) in edits {
        if b.is_empty() {
            b.push(byte);
            continue;
        }
        let at = pos % b.len();
        let end = (at + len % 16).min(b.len());
        match op % 8 {
            0 => {
                b.drain(at..end);
            }
            1 => {
                let dup: Vec<u8> = b[at..end].to_vec();
                b.splice(at..at, dup);
            }
            2 => b[at] = byte,
            3 => b[at] ^= 1 << (byte % 8),
            4 => b.truncate(at),
            5 => {
                let src = seeds[other % seeds.len()];
                if !src.is_empty() {
                    let from = len.wrapping_mul(31) % src.len();
                    let to = (from + 1 + len % 200).min(src.len());
                    b.splice(at..at, src[from..to].iter().copied());
                }
            }
            _ if !tokens.is_empty() => {
                let t = tokens[usize::from(byte) % tokens.len()];
                b.splice(at..at, t.iter().copied());
            }
            _ => b.insert(at, byte),
        }
    }
    b
}
