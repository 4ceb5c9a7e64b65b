fn main() {
    for file in std::env::args().skip(1) {
        let plant = s2c::lti::Plant::from_json_path(&file).unwrap();
        let sys = plant.performance_channel();
        let t = std::time::Instant::now();
        let h = s2c::verify::hinf_norm(&sys, &s2c::verify::HinfNormOptions::default()).unwrap();
        println!(
            "{file}: it {} value {} w {} {:?}",
            h.iterations,
            h.value,
            h.peak_frequency,
            t.elapsed()
        );
    }
}
