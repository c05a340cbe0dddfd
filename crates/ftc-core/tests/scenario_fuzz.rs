//! A scenario that validates never panics in the simulation, and the loader never panics on
//! random or mutated files (property tests).

use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario, CONTROLLERS, SCENARIOS};
use proptest::prelude::*;

/// Every number in the TOML text of a built-in, as (byte range) for mutation.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'=' {
            let mut j = i + 1;
            while j < b.len() && b[j] == b' ' {
                j += 1;
            }
            let start = j;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.' || b[j] == b'-' || b[j] == b'e') {
                j += 1;
            }
            if j > start {
                spans.push((start, j));
            }
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

fn short(mut s: Scenario) -> Scenario {
    // Keep runs short: the property is about panics, not long-run behaviour.
    s.timing.duration = s.timing.duration.min(0.05);
    s.timing.sample_period = s.timing.sample_period.max(1e-3);
    s.timing.plant_substeps = s.timing.plant_substeps.min(20);
    s.observers.fxtsmo.substeps = s.observers.fxtsmo.substeps.min(20);
    s.observers.fxtsosmo.substeps = s.observers.fxtsosmo.substeps.min(20);
    s
}

const VALUES: [&str; 14] = ["0", "-1", "1e300", "-1e300", "0.5", "3", "1e-300", "nan", "inf", "-inf", "2.0", "99", "1.0e-9", "7"];

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Replace up to four numbers of a built-in file with extreme or odd values: loading never
    /// panics, and whatever validates runs without panicking, every controller.
    #[test]
    fn mutated_numbers_never_panic(which in 0usize..3, edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..VALUES.len()), 1..5), ctl in 0usize..CONTROLLERS.len()) {
        let text = Scenario::builtin(SCENARIOS[which]).unwrap().to_toml();
        let spans = number_spans(&text);
        let mut chosen: Vec<(usize, usize, &str)> = edits.iter().map(|(ix, v)| { let (a, b) = spans[ix.index(spans.len())]; (a, b, VALUES[*v]) }).collect();
        chosen.sort_by_key(|c| std::cmp::Reverse(c.0));
        chosen.dedup_by_key(|c| c.0);
        let mut t = text.clone();
        for (a, b, v) in chosen {
            t.replace_range(a..b, v);
        }
        if let Ok(s) = Scenario::from_toml(&t, "mutated.toml") {
            let s = short(s);
            let mut run = RunSpec { controller: CONTROLLERS[ctl].into(), observer: None, ..RunSpec::of(&s) };
            // A law that uses a compensation gets the FxTSOSMO driving it.
            if BuiltRun::akb(&s, &run).is_ok_and(|p| p.online.controller_uses_compensation()) {
                run.observer = Some("fxtsosmo".into());
            }
            if let Ok(mut p) = BuiltRun::akb(&s, &run) {
                let r = p.simulate();
                for k in 0..r.recording.rows() {
                    prop_assert!(r.recording.row(k).iter().all(|v| v.is_finite()), "a recorded row holds a non-finite value");
                }
            }
        }
    }

    /// Arbitrary edits of the text (bytes deleted, inserted, swapped) never panic the loader.
    #[test]
    fn mutated_text_never_panics_the_loader(which in 0usize..3, cuts in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8)) {
        let mut bytes = Scenario::builtin(SCENARIOS[which]).unwrap().to_toml().into_bytes();
        for (ix, byte, op) in cuts {
            let i = ix.index(bytes.len());
            match op {
                0 => { bytes.remove(i); }
                1 => bytes.insert(i, byte),
                _ => bytes[i] = byte,
            }
        }
        if let Ok(text) = String::from_utf8(bytes) {
            let _ = Scenario::from_toml(&text, "fuzz.toml");
        }
    }
}

#[test]
fn a_missing_key_is_named() {
    let text = Scenario::paper_fault().to_toml().replacen("dwell = 0.02\n", "", 1);
    let e = Scenario::from_toml(&text, "m.toml").unwrap_err().to_string();
    assert!(e.contains("missing field `dwell`"), "{e}");
}
