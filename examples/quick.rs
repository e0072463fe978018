use eelswimmer::Swimmer;
fn main() {
    let mut s = Swimmer::paper_initial();
    let t0 = std::time::Instant::now();
    for k in 1..=40 {
        s.advance_to(k as f64 * 0.5).unwrap();
        let o = s.outputs();
        let d = s.diagnostics();
        println!(
            "t={:5.1} x={:8.4} y={:8.4} hd={:7.4} u={:7.4} Pf={:8.4} Pa={:8.4} dKE+Pf={:8.4} cyc={} v={:.4} eta={:.4} St={:.4} N0err={:.2e} C0={:.2e}",
            o.time,
            o.head_x,
            o.head_y,
            o.heading,
            o.forward_speed,
            o.power_fluid,
            o.power_actuation,
            d.evaluation.kinetic_energy_rate + o.power_fluid,
            o.cycle_count,
            o.cycle_mean_speed,
            o.cycle_efficiency,
            o.cycle_strouhal,
            ((d.internal_force_at_nose[0] - d.evaluation.nose_force[0])
                .hypot(d.internal_force_at_nose[1] - d.evaluation.nose_force[1])),
            d.bending_at_nose
        );
    }
    println!("wall {:?}", t0.elapsed());
}
