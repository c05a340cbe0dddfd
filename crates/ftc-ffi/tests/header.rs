//! `include/ftc.h` is what cbindgen generates from this crate today: C users never compile
//! against a stale header. Regenerate with `FTC_BLESS=1 cargo test -p ftc-ffi --test suite header::`.

use std::path::Path;

#[test]
fn header_is_up_to_date() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed_path = crate_dir.join("../../include/ftc.h");
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let bindings = cbindgen::Builder::new().with_config(config).with_src(crate_dir.join("src/lib.rs")).generate().expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).expect("the header is UTF-8");
    if std::env::var_os("FTC_BLESS").is_some() {
        std::fs::create_dir_all(committed_path.parent().unwrap()).unwrap();
        std::fs::write(&committed_path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&committed_path).unwrap_or_default();
    if committed != generated {
        let line = committed.lines().zip(generated.lines()).position(|(a, b)| a != b).map_or_else(|| "the end".to_string(), |i| format!("line {}", i + 1));
        panic!("include/ftc.h is out of date with crates/ftc-ffi (first difference at {line}); regenerate it with `FTC_BLESS=1 cargo test -p ftc-ffi --test suite header::` and commit it");
    }
}
