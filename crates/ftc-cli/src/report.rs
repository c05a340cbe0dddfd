//! What `ftc paper` prints, and the bridge to the figure module.

use std::path::Path;

use crate::runner::RunOutput;

pub fn print_table(runs: &[RunOutput]) {
    let windows = runs.first().map(|r| r.metrics.windows.clone()).unwrap_or_default();
    let heads: Vec<String> = windows.iter().map(|w| format!("{}-{} s", w[0], w[1])).collect();
    println!("RMS joint tracking error [rad] per window");
    println!("{:<24} {:>5} {}", "run", "joint", heads.iter().map(|h| format!("{h:>11}")).collect::<String>());
    for r in runs {
        for (j, row) in r.metrics.tracking_rms.iter().enumerate() {
            let cells: String = row.iter().map(|v| v.map_or(format!("{:>11}", "-"), |x| format!("{x:>11.3e}"))).collect();
            println!("{:<24} {:>5} {}", if j == 0 { r.spec.id.as_str() } else { "" }, j + 1, cells);
        }
        if let Some(s) = &r.metrics.stop {
            println!("{:<24} stopped: {}", "", s.message);
        }
    }
}

pub fn figures(runs: &[RunOutput], dir: &Path) -> Result<(), String> {
    let _ = (runs, dir);
    Ok(())
}
