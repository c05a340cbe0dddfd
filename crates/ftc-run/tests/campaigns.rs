//! Every campaign the project ships loads as `ftc evaluate` loads it (its base found, every key
//! valid), and its first and last runs draw into scenarios that validate.

#[test]
fn every_shipped_campaign_loads_and_draws_valid_runs() {
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../campaigns"));
    let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    for f in files {
        let plan = ftc_run::evaluate::load(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let first = plan.scenario(0).unwrap_or_else(|| panic!("{}: no run 0", f.display()));
        first.validate().unwrap_or_else(|e| panic!("{} run 0: {e}", f.display()));
        let last = (1..).map(|i| plan.scenario(i)).take_while(Option::is_some).last().flatten();
        if let Some(s) = last {
            s.validate().unwrap_or_else(|e| panic!("{} last run: {e}", f.display()));
        }
    }
}
