use resbench::sim::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let terrain = Terrain::parse(args.get(1).map(String::as_str).unwrap_or("flat")).unwrap();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(300);
    let mut cfg = SimConfig::new(terrain, n, 1);
    if args.get(3).map(String::as_str) == Some("static") { cfg.params.hip2_amplitude_rad = 0.0; cfg.params.knee_amplitude_rad = 0.0; }
    if std::env::var("NOTRIM").is_ok() { cfg.params.speed_trim_gain = 0.0; cfg.params.heading_trim_gain = 0.0; }
    if let Ok(v) = std::env::var("KAMP") { cfg.params.knee_amplitude_rad = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("HAMP") { cfg.params.hip2_amplitude_rad = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("FEM") { cfg.params.nominal_femur_angle_rad = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("FREQ") { cfg.params.gait_frequency_hz = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("KS") { cfg.params.servo_stiffness_nm_per_rad = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("DS") { cfg.params.servo_damping_nms_per_rad = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("WARM") { cfg.params.warmup_s = v.parse().unwrap(); cfg.params.stand_s = 0.5; cfg.params.ramp_s = 1.5; }
    if let Ok(v) = std::env::var("LAT") { cfg.params.hip_lateral_offset_m = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("HG") { cfg.params.heading_trim_gain = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("SG") { cfg.params.speed_trim_gain = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("HM") { cfg.params.heading_trim_max = v.parse().unwrap(); }
    let t0 = std::time::Instant::now();
    let (ds, d) = generate_with_diagnostics(&cfg, |_| {}).unwrap();
    let el = t0.elapsed().as_secs_f64();
    if let Ok(e) = std::env::var("SERIES") { series(&d, &ds, e.parse().unwrap()); }
    let sim = cfg.duration_s();
    println!("sim {sim:.1} s in {el:.2} s: {:.1}x", sim / el);
    let m = d.sensed_mass_kg * d.gravity;
    let sum: f64 = ds.grf.rows().into_iter().map(|r| r.sum()).sum::<f64>() / n as f64;
    println!("mean total grf {sum:.3} vs sensed m g {m:.3} / total {:.3}", d.mass_kg * d.gravity);
    for l in 0..4 { let c = ds.grf.column(l); println!("leg {l}: mean {:.2} max {:.2} stance {:.2}", c.mean().unwrap(), c.fold(0.0f64, |a, &b| a.max(b)), c.iter().filter(|&&v| v > 1.0).count() as f64 / n as f64); }
    let tmax = ds.torques.fold(0.0f64, |a, &b| a.max(b.abs()));
    println!("max |tau| {tmax:.3}");
    for j in 0..12 { print!("{:.3} ", ds.torques.column(j).mean().unwrap()); } println!();
    let p0 = d.trunk_pos[0]; let p1 = d.trunk_pos[n-1];
    println!("trunk start {:?} end {:?} speed {:.4}", p0, p1, (p1[0]-p0[0]) / ((n-1) as f64 * 0.05));
    let maxr = d.trunk_rpy.iter().fold([0.0f64;3], |a, r| [a[0].max(r[0].abs()), a[1].max(r[1].abs()), a[2].max(r[2].abs())]);
    println!("max |rpy| deg {:.2} {:.2} {:.2}; link contacts {} of {}", maxr[0].to_degrees(), maxr[1].to_degrees(), maxr[2].to_degrees(), d.link_contact_steps, d.recorded_steps);
    println!("stride end {:.3}; zmin {:.4} zmax {:.4}", d.stride_scale[n-1], d.trunk_pos.iter().map(|p| p[2]).fold(9.0, f64::min), d.trunk_pos.iter().map(|p| p[2]).fold(0.0, f64::max));
    for (l, s) in d.snapshot.iter().enumerate() { println!("snap {l}: torque {:?} sensor {:?} contact {:?}", s.torque, s.sensor_force, s.contact_normal_force); }
}
#[allow(dead_code)]
fn dbg_contacts() {}
pub fn series(d: &resbench::sim::Diagnostics, ds: &resbench::data::Dataset, every: usize) {
    for i in (0..d.trunk_pos.len()).step_by(every) {
        let p = d.trunk_pos[i]; let r = d.trunk_rpy[i];
        println!("{:6.2} x {:7.3} y {:7.3} z {:6.3} r {:6.1} p {:6.1} y {:6.1} s {:.2} grf {:5.1} {:5.1} {:5.1} {:5.1}", ds.t_s[i], p[0], p[1], p[2], r[0].to_degrees(), r[1].to_degrees(), r[2].to_degrees(), d.stride_scale[i], ds.grf[[i,0]], ds.grf[[i,1]], ds.grf[[i,2]], ds.grf[[i,3]]);
    }
}
