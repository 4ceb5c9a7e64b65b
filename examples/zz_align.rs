use std::time::Instant;
fn main() {
    let mut args = std::env::args().skip(1);
    let shift: usize = args.next().unwrap().parse().unwrap();
    let reps: usize = args.next().unwrap().parse().unwrap();
    let file = args.next().unwrap();
    let _dummy: Vec<u8> = vec![1u8; shift];
    let plant = s2c::lti::Plant::from_json_path(&file).unwrap();
    let sys = plant.performance_channel();
    let opts = s2c::verify::HinfNormOptions::default();
    let mut times = Vec::new();
    for _ in 0..reps {
        let t = Instant::now();
        let h = s2c::verify::hinf_norm(std::hint::black_box(&sys), &opts).unwrap();
        std::hint::black_box(h);
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!("{shift}: {:.3e}", times[reps / 2]);
}
