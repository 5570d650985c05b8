//! Flies one case N times: a steady measure of the cost of a flight as an
//! instruction count, where wall-clock benchmarks are too noisy (a shared or
//! virtual machine). The count is deterministic, so two versions compare to a
//! fraction of a percent:
//!
//! ```sh
//! cargo build --release -p sdps-core --example one_flight
//! valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
//!     target/release/examples/one_flight examples/validation-vehicle.toml nohistory 6
//! ```
//!
//! Run it with N = 1 and N = 6: the difference over 5 is the cost of one
//! flight without the set-up. Arguments: the case file, `history` to record
//! the history (anything else: not), N (default 10).

use sdps_core::case::Case;
use sdps_core::flight::FlightSetup;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(file) = args.next() else {
        eprintln!("usage: one_flight CASE.toml [history|nohistory] [N]");
        std::process::exit(2);
    };
    let record = args.next().is_some_and(|a| a == "history");
    let n: usize = match args.next().map(|a| a.parse()) {
        None => 10,
        Some(Ok(n)) => n,
        Some(Err(_)) => {
            eprintln!("one_flight: N must be a whole number");
            std::process::exit(2);
        }
    };
    let setup = match Case::from_path(std::path::Path::new(&file)).and_then(|c| FlightSetup::from_case(&c)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("one_flight: {e}");
            std::process::exit(2);
        }
    };
    let mut apogee_sum_m = 0.0;
    for _ in 0..n {
        apogee_sum_m += setup.run(record).summary.apogee_agl_m.unwrap_or(0.0);
    }
    println!("{:.3} m mean apogee over {n} flights", apogee_sum_m / n.max(1) as f64);
}
