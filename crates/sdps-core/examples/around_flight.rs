//! The cost of what surrounds a flight, N times over, as a steady instruction
//! count (see `one_flight.rs` for why counts rather than wall time):
//!
//! ```sh
//! cargo build --release -p sdps-core --example around_flight
//! valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
//!     target/release/examples/around_flight build examples/validation-vehicle.toml 11
//! ```
//!
//! Modes (the difference between N = 11 and N = 1, over 10, is the cost of one):
//! - `parse CASE N`: reads and checks the case file N times;
//! - `build CASE N`: reads it once, builds its `FlightSetup` N times;
//! - `mc CASE N [THREADS]`: flies N samples of the case's `[montecarlo]` plan
//!   on THREADS threads (default 1) and prints the wall time; the per-sample
//!   overhead is this less the flights: run it on one thread under
//!   `valgrind --tool=callgrind` and compare the inclusive counts of
//!   `Plan::run_sample` and `FlightSetup::run`.

use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;
use sdps_core::montecarlo::Plan;
use std::path::Path;

fn fail(msg: impl std::fmt::Display) -> ! {
    eprintln!("around_flight: {msg}");
    std::process::exit(2);
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [mode, file, rest @ ..] = args.as_slice() else {
        fail("usage: around_flight parse|build|mc CASE.toml [N]");
    };
    let n: u64 = match rest.first().map(|a| a.parse()) {
        None => 10,
        Some(Ok(n)) => n,
        Some(Err(_)) => fail("N must be a whole number"),
    };
    let path = Path::new(file);
    let case = Case::from_path(path).unwrap_or_else(|e| fail(e));
    match mode.as_str() {
        "parse" => {
            for _ in 1..n {
                Case::from_path(path).unwrap_or_else(|e| fail(e));
            }
            println!("{n} reads of {}", case.name);
        }
        "build" => {
            let mut mass_kg = 0.0;
            for _ in 0..n {
                let setup = FlightSetup::from_case(&case).unwrap_or_else(|e| fail(e));
                mass_kg += setup.parachutes.len() as f64 + setup.max_time_s;
            }
            println!("{n} builds of {} ({mass_kg})", case.name);
        }
        "mc" => {
            let plan = Plan::monte_carlo(&case, Some(n), None).unwrap_or_else(|e| fail(e));
            let indices: Vec<u64> = (0..n).collect();
            let threads: usize = match rest.get(1).map(|a| a.parse()) {
                None => 1,
                Some(Ok(t)) => t,
                Some(Err(_)) => fail("THREADS must be a whole number"),
            };
            let start = std::time::Instant::now();
            let results = plan.run(&indices, threads).unwrap_or_else(|e| fail(e));
            let seconds = start.elapsed().as_secs_f64();
            let apogee_m: f64 = results
                .iter()
                .filter_map(|r| r.summary.as_ref().and_then(|s| s.apogee_agl_m))
                .sum();
            println!(
                "{n} samples on {threads} threads in {seconds:.3} s ({:.0} flights/s), mean apogee {:.6} m",
                n as f64 / seconds,
                apogee_m / n.max(1) as f64
            );
        }
        other => fail(format!("unknown mode {other}: parse, build or mc")),
    }
}
