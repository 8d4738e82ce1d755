//! Draw a run's curves.svg from its metrics.csv, e.g. for a run folder written before
//! runs carried one: `cargo run -p bot-host-plots --example curves -- RUN/metrics.csv OUT.svg`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [csv, out] = args.as_slice() else {
        eprintln!("usage: curves METRICS_CSV OUT_SVG");
        return ExitCode::from(2);
    };
    let drawn = std::fs::read_to_string(csv)
        .map_err(|e| e.to_string())
        .and_then(|text| bot_host_plots::training_curves(&text).map_err(|e| e.to_string()))
        .and_then(|svg| std::fs::write(out, svg).map_err(|e| format!("{out}: {e}")));
    match drawn {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{csv}: {e}");
            ExitCode::FAILURE
        }
    }
}
