//! Bad robot files never panic: every fixture cut short at many places, and with each number
//! replaced by a bad one, loads or returns an error (for MJCF one that names file and line).

use std::path::PathBuf;

use ftc_dynamics::{to_mjcf, InertiaChecks, MjcfOptions, Model, UrdfOptions};

fn fixtures() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "urdf" || e == "xml")).map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap())).collect();
    v.sort();
    v
}

/// Loads `text` as its kind; exporting what loads to MJCF must not panic either.
fn load(name: &str, text: &str) {
    let model = if name.ends_with(".urdf") {
        Model::load_urdf_str(text, &UrdfOptions::default()).map(|l| l.model)
    } else {
        let r = Model::load_mjcf_str(text, name, InertiaChecks::Lenient);
        if let Err(e) = &r {
            assert!(e.to_string().starts_with(name), "{e}");
        }
        r.map(|l| l.model)
    };
    if let Ok(m) = model {
        let _ = to_mjcf(&m, &MjcfOptions::default());
    }
}

#[test]
fn truncated_files_are_errors_not_panics() {
    for (name, text) in fixtures() {
        let step = (text.len() / 150).max(1);
        for cut in (0..text.len()).step_by(step).filter(|&c| text.is_char_boundary(c)) {
            load(&name, &text[..cut]);
        }
    }
}

#[test]
fn bad_numbers_are_errors_not_panics() {
    for (name, text) in fixtures() {
        // Every quoted attribute value, one at a time.
        let quotes: Vec<usize> = text.match_indices('"').map(|(i, _)| i).collect();
        for pair in quotes.chunks(2).filter(|p| p.len() == 2) {
            for bad in ["nan", "-1", "1e400", "", "0 0", "x"] {
                let mut t = text.clone();
                t.replace_range(pair[0] + 1..pair[1], bad);
                load(&name, &t);
            }
        }
    }
}
