//! Times s2c's H∞ norm of the w → z channel of plant files: the Rust half of
//! `benches/reference/hinf_ab13dd.py`, which compares it with python-control's AB13DD.
//!
//! ```text
//! cargo run --release --example hinf_timing -- REPEATS FILE...
//! ```
//! For each file prints one JSON line `{"file", "nx", "hinf", "peak_frequency",
//! "seconds"}`, `seconds` the median wall time of REPEATS calls of
//! `s2c::verify::hinf_norm` with default options (the reading of the file excluded).

use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let repeats: usize = args
        .next()
        .ok_or("usage: hinf_timing REPEATS FILE...")?
        .parse()?;
    for file in args {
        let plant = s2c::lti::Plant::from_json_path(&file)?;
        let sys = plant.performance_channel();
        let opts = s2c::verify::HinfNormOptions::default();
        let mut times = Vec::with_capacity(repeats.max(1));
        let mut norm = None;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let h = s2c::verify::hinf_norm(std::hint::black_box(&sys), &opts)?;
            times.push(start.elapsed().as_secs_f64());
            norm = Some(h);
        }
        times.sort_by(f64::total_cmp);
        let h = norm.ok_or("no run")?;
        println!(
            "{{\"file\": {:?}, \"nx\": {}, \"hinf\": {:e}, \"peak_frequency\": {:e}, \"seconds\": {:e}}}",
            file,
            sys.nx(),
            h.value,
            h.peak_frequency,
            times[times.len() / 2]
        );
    }
    Ok(())
}
