//! Resource limits checked before anything is allocated: a scenario that asks for more
//! particles than the machine can hold is refused with the numbers, instead of building for
//! seconds and then aborting on memory.

use crate::spec::{ParticleSpec, Scenario};

/// Hard cap on the particles of one scenario: particle ids are 32-bit, and the neighbour
/// list's offsets are too.
pub const MAX_PARTICLES: f64 = 1.0e9;

/// Memory budgeted per particle while a scenario is built and run (bytes): twice the peak
/// measured on the 20,000-disc settling benchmark (about 1 kB per particle, BENCHMARKS.md),
/// for the generators' and the neighbour search's temporary arrays.
pub const BYTES_PER_PARTICLE: f64 = 2048.0;

/// An upper bound on the particles a generator makes (exact for lattices; for a coating or a
/// packing, the area over the smallest disc's area). Computed in f64 so that no count overflows.
pub fn particle_upper_bound(p: &ParticleSpec) -> f64 {
    match p {
        ParticleSpec::Single { .. } => 1.0,
        ParticleSpec::JitteredLattice { columns, rows, .. }
        | ParticleSpec::HexagonalLattice { columns, rows, .. } => {
            f64::from(*columns) * f64::from(*rows)
        }
        ParticleSpec::DensePacking { size, radius, .. } => {
            crate::packing::upper_bound(*size, radius.0)
        }
        ParticleSpec::ColumnarCoating {
            length,
            height,
            diameter,
            roughness,
            ..
        } => {
            let area = length.abs() * (height.abs() + roughness.abs());
            let disc = std::f64::consts::PI * (diameter.0 / 2.0).powi(2);
            // NaN or a zero diameter: the generator's own checks refuse those
            if disc > 0.0 {
                (area / disc).ceil()
            } else {
                0.0
            }
        }
    }
}

/// Memory available to this process (bytes), from `/proc/meminfo` where there is one.
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuse a scenario whose particles cannot fit: more than [`MAX_PARTICLES`], or more than
/// the available memory at [`BYTES_PER_PARTICLE`] each. `Err` carries the message.
pub fn check_particle_count(s: &Scenario, memory: Option<f64>) -> Result<(), String> {
    let counts: Vec<f64> = s.particles.iter().map(particle_upper_bound).collect();
    let total: f64 = counts.iter().sum::<f64>() + s.bodies.len() as f64;
    // the generator that asks for the most, named by the fields that set its count
    let culprit = counts
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, n)| {
            let (field, how) = match s.particles[k] {
                ParticleSpec::ColumnarCoating { .. } => {
                    ("length", "length × height over the smallest disc's area")
                }
                ParticleSpec::DensePacking { .. } => {
                    ("size", "the box area over the smallest disc's area")
                }
                ParticleSpec::Single { .. } => ("position", "one disc"),
                _ => ("columns", "columns × rows"),
            };
            format!("particles[{k}].{field} ({how}: {n:.3e} discs): ")
        })
        .unwrap_or_default();
    if total > MAX_PARTICLES {
        return Err(format!(
            "{culprit}the scenario asks for {total:.3e} discs, above the limit of {MAX_PARTICLES:.0e} per scenario"
        ));
    }
    if let Some(bytes) = memory {
        let need = total * BYTES_PER_PARTICLE;
        if need > bytes {
            return Err(format!(
                "{culprit}the scenario asks for {total:.3e} discs, about {:.1} GiB at {BYTES_PER_PARTICLE} B each, but {:.1} GiB of memory is available (a length in the wrong unit?)",
                need / 1073741824.0,
                bytes / 1073741824.0
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice(columns: u32, rows: u32) -> Scenario {
        let text = format!(
            r#"Scenario(name: "x", shape: disc(thickness: 1e-3), time_step: 1e-6, skin: 1e-4,
            materials: [(name: "a", youngs_modulus: 1e9, poisson_ratio: 0.3, density: 1000.0)],
            laws: [], particles: [jittered_lattice(origin: (0.0, 0.0), columns: {columns}, rows: {rows},
            spacing: 1e-3, diameter: (5e-4, 8e-4), material: "a")], stages: [(name: "s", steps: 1)])"#
        );
        crate::parse(&text, "x.ron").unwrap()
    }

    #[test]
    fn counts_do_not_overflow_and_huge_lattices_are_refused() {
        let s = lattice(u32::MAX, u32::MAX);
        let e = check_particle_count(&s, None).unwrap_err();
        assert!(e.contains("1.845e19") && e.contains("limit"), "{e}");
        let s = lattice(100_000, 250);
        // 25 M discs in 8 GiB: refused with both numbers
        let e = check_particle_count(&s, Some(8.0 * 1073741824.0)).unwrap_err();
        assert!(e.contains("2.500e7") && e.contains("8.0 GiB"), "{e}");
        assert!(check_particle_count(&lattice(80, 30), Some(8.0 * 1073741824.0)).is_ok());
    }
}
