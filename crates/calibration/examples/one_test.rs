//! Run one virtual test at the mid levels of a calibration file and print its readings.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let file = &args[1];
    let kind = tribodem_calibration::TestKind::from_name(&args[2]).expect("test name");
    let c = tribodem_calibration::parse(&std::fs::read_to_string(file).unwrap(), file).unwrap();
    let rows = c.levels.as_rows();
    let micro =
        tribodem_calibration::MicroParameters::from_array(std::array::from_fn(|k| rows[k][1]));
    let t0 = std::time::Instant::now();
    let r = tribodem_calibration::run_test(kind, &c.specimen, &micro, c.seed).unwrap();
    println!(
        "{} particles, {} bonds, {} steps, dt {:e}, cracks {:?}, halted {:?}, {:.1} s",
        r.particles,
        r.bonds,
        r.steps,
        r.time_step,
        r.cracks,
        r.halted,
        t0.elapsed().as_secs_f64()
    );
    for x in &r.readings {
        println!("{} = {:e} {}", x.name, x.value, x.unit);
    }
    std::fs::write(format!("/tmp/{}.csv", kind.name()), r.csv()).unwrap();
}
