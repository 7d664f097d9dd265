//! Hertz contact analytics (Johnson, *Contact Mechanics*, 1985, ch. 3–4; docs/VALIDATION.md §3.1–3.2).
//!
//! * Point contact (sphere on flat), load P (N):
//!   a = (3PR*/(4E*))^{1/3}, p0 = 3P/(2πa²), δ = a²/R*, edge tension σ_r = (1 − 2ν)p0/3,
//!   maximum subsurface shear τ1 on the axis from σ_z/p0 = −1/(1+ζ²),
//!   σ_r/p0 = −(1+ν)[1 − ζ atan(1/ζ)] + 1/(2(1+ζ²)), ζ = z/a (Johnson eq. 3.45).
//! * Line contact (cylinder on flat, 2D discs), load P' per unit length (N/m):
//!   b = √(4P'R*/(πE*)), p0 = 2P'/(πb), τ1 from σ_x/p0 = −[(1+2ζ²)/√(1+ζ²) − 2ζ],
//!   σ_z/p0 = −1/√(1+ζ²), ζ = z/b: 0.3003 p0 at 0.7862 b, independent of ν. A frictionless
//!   line contact has no tensile surface stress, and no unique P'–δ relation (Johnson §5.6).
//! * Cone crack (Lawn's relation for a well-developed cone crack, the form of the TBC study's
//!   eq. 18, whose exact typography is not in our copy): P / c^{3/2} = K_IC / χ, so
//!   c = (χ P / K_IC)^{2/3}.
//!
//! E* is the standard 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2: for WC on LZO it gives 144.49 GPa, not
//! the study's 133.43 GPa, which no standard variant reproduces (docs/VALIDATION.md HZ-1, §2.5).

use serde::Serialize;

/// Contact geometry of the analytics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HertzGeometry {
    /// Sphere on flat (3D point contact); load in N.
    Point,
    /// Cylinder on flat (2D line contact); load per unit length in N/m.
    Line,
}

/// Results of a Hertz analysis, SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HertzResult {
    /// Effective modulus E* (Pa).
    pub effective_modulus: f64,
    /// Contact radius a (point) or half-width b (line) (m).
    pub contact_radius: f64,
    /// Maximum pressure p0 (Pa).
    pub max_pressure: f64,
    /// Mean pressure (Pa).
    pub mean_pressure: f64,
    /// Maximum tensile stress, at the contact edge (Pa); 0 for a line contact.
    pub max_tensile_stress: f64,
    /// Maximum subsurface shear stress τ1 (Pa).
    pub max_shear_stress: f64,
    /// Depth of τ1 below the surface (m).
    pub max_shear_depth: f64,
    /// Indentation δ = a²/R* (m); none for a line contact.
    pub indentation: Option<f64>,
    /// Cone-crack length c (m) when K_IC and χ are given.
    pub cone_crack_length: Option<f64>,
}

/// Maximise f on [lo, hi] by golden-section search (f unimodal there).
fn maximise(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    for _ in 0..200 {
        if f(x1) > f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
        x1 = hi - g * (hi - lo);
        x2 = lo + g * (hi - lo);
    }
    let x = 0.5 * (lo + hi);
    (f(x), x)
}

/// Maximum of τ1/p0 on the axis of a point contact and its depth z/a, for Poisson ratio ν.
pub fn point_max_shear(nu: f64) -> (f64, f64) {
    let tau = |z: f64| {
        let sz = -1.0 / (1.0 + z * z);
        let sr = -(1.0 + nu) * (1.0 - z * (1.0 / z).atan()) + 0.5 / (1.0 + z * z);
        0.5 * (sz - sr).abs()
    };
    maximise(tau, 0.05, 2.0)
}

/// Maximum of τ1/p0 under a line contact and its depth z/b (independent of ν).
pub fn line_max_shear() -> (f64, f64) {
    let tau = |z: f64| {
        let root = (1.0 + z * z).sqrt();
        let sx = -((1.0 + 2.0 * z * z) / root - 2.0 * z);
        let sz = -1.0 / root;
        0.5 * (sx - sz).abs()
    };
    maximise(tau, 0.05, 3.0)
}

/// The 2D thickness t (m) at which a line contact of the same R* and E* carries a ball's
/// load P (N) with the ball's Hertz peak pressure: p0_line = √(P' E*/(π R*)) = p0_point
/// gives the line load P' = π R* p0²/E* and t = P/P'. A stated principle for choosing a 2D
/// model's thickness (issue 30): the 2D contact is then as severe at its peak as the 3D one.
/// With a = (3PR*/(4E*))^{1/3}, t = π a / 3.
pub fn line_thickness_for_point_peak_pressure(
    load: f64,
    effective_radius: f64,
    effective_modulus: f64,
) -> f64 {
    let p0 = analyse(
        HertzGeometry::Point,
        load,
        effective_radius,
        effective_modulus,
        0.0,
        None,
    )
    .max_pressure;
    let line_load = std::f64::consts::PI * effective_radius * p0 * p0 / effective_modulus;
    load / line_load
}

/// Cone-crack length c = (χ P / K_IC)^{2/3} (m) for load P (N), K_IC (Pa·√m), χ (–).
pub fn cone_crack_length(load: f64, fracture_toughness: f64, chi: f64) -> f64 {
    (chi * load / fracture_toughness).powf(2.0 / 3.0)
}

/// Hertz analysis of a contact of effective radius R* (m) and modulus E* (Pa) under `load`
/// (N for a point, N/m for a line); `nu` is the Poisson ratio of the body whose stresses are
/// reported (the sample); `crack` = (K_IC, χ).
pub fn analyse(
    geometry: HertzGeometry,
    load: f64,
    effective_radius: f64,
    effective_modulus: f64,
    nu: f64,
    crack: Option<(f64, f64)>,
) -> HertzResult {
    let (r, e) = (effective_radius, effective_modulus);
    let p = load.max(0.0);
    let cone_crack_length = crack.map(|(k, chi)| cone_crack_length(p, k, chi));
    match geometry {
        HertzGeometry::Point => {
            let a = (3.0 * p * r / (4.0 * e)).cbrt();
            let p0 = if a > 0.0 {
                3.0 * p / (2.0 * std::f64::consts::PI * a * a)
            } else {
                0.0
            };
            let (tau, depth) = point_max_shear(nu);
            HertzResult {
                effective_modulus: e,
                contact_radius: a,
                max_pressure: p0,
                mean_pressure: 2.0 * p0 / 3.0,
                max_tensile_stress: (1.0 - 2.0 * nu) * p0 / 3.0,
                max_shear_stress: tau * p0,
                max_shear_depth: depth * a,
                indentation: Some(a * a / r),
                cone_crack_length,
            }
        }
        HertzGeometry::Line => {
            let b = (4.0 * p * r / (std::f64::consts::PI * e)).sqrt();
            let p0 = if b > 0.0 {
                2.0 * p / (std::f64::consts::PI * b)
            } else {
                0.0
            };
            let (tau, depth) = line_max_shear();
            HertzResult {
                effective_modulus: e,
                contact_radius: b,
                max_pressure: p0,
                mean_pressure: std::f64::consts::PI * p0 / 4.0,
                max_tensile_stress: 0.0,
                max_shear_stress: tau * p0,
                max_shear_depth: depth * b,
                indentation: None,
                cone_crack_length,
            }
        }
    }
}

/// The Hertz line-contact pressure profile p(x) = p0 √(1 − ((x − x_c)/b)²) read from the
/// normal forces of the discrete contacts that carry a probe (a DEM measurement of b and p0,
/// docs/VALIDATION.md §3.2: a 2D line contact is verified on b and p0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineProfile {
    /// Centre of the contact x_c (m, along the surface).
    pub centre: f64,
    /// Half-width b (m).
    pub half_width: f64,
    /// Peak pressure p0 (Pa): the fitted centre force over the tributary area s·t of one
    /// contact (s: the mean spacing of the loaded contacts, t: the thickness).
    pub max_pressure: f64,
    /// Load per unit length P' = Σf/t (N/m).
    pub load: f64,
    /// Half-width b (m) from the second moment of the forces alone, no fit: a Hertz
    /// pressure p0 √(1 − x²/b²) has ∫x²p dx / ∫p dx = b²/4, so b = 2 √(σ² − s²/12), with σ²
    /// the force-weighted variance of the contact positions and s²/12 Sheppard's correction
    /// for sampling at spacing s (tributary widths; within 0.05 % of b for b ≥ 5 s).
    pub moment_half_width: f64,
    /// Peak pressure p0 (Pa) from the most loaded contact alone, no fit: its force over its
    /// tributary area s·t, divided by the mean of the Hertz shape √(1 − x²/b²) over its
    /// width (at the fitted centre, with `moment_half_width`; a correction of 0.14 % at
    /// b = 5.4 s, less on finer samplings).
    pub peak_max_pressure: f64,
}

/// The minimum of `f` on [lo, hi] by golden section (`iterations` steps).
fn golden_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, iterations: usize) -> f64 {
    let golden = 0.5 * (5f64.sqrt() - 1.0);
    let (mut m1, mut m2) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
    let (mut f1, mut f2) = (f(m1), f(m2));
    // one new evaluation per step: the surviving inner point is the next step's other one
    for _ in 0..iterations {
        if f1 < f2 {
            hi = m2;
            (m2, f2) = (m1, f1);
            m1 = hi - golden * (hi - lo);
            f1 = f(m1);
        } else {
            lo = m1;
            (m1, f1) = (m2, f2);
            m2 = lo + golden * (hi - lo);
            f2 = f(m2);
        }
    }
    0.5 * (lo + hi)
}

/// Mean of the unit Hertz profile √(1 − (x/b)²) over the width `s` centred on `x`: the
/// share of the pressure a contact carries over its tributary width. (A point sample there
/// instead biases the fitted b by about 1 % at five contacts per half-width.)
fn tributary_mean(x: f64, b: f64, s: f64) -> f64 {
    // ∫ √(1 − u²) du = ½ (u √(1 − u²) + asin u), over the window clipped to [−1, 1]
    let integral = |u: f64| {
        let u = u.clamp(-1.0, 1.0);
        0.5 * (u * (1.0 - u * u).sqrt() + u.asin())
    };
    b / s * (integral((x + 0.5 * s) / b) - integral((x - 0.5 * s) / b))
}

/// Fit [`LineProfile`] to contact forces `points` = (x (m), normal force (N) ≥ 0) of a 2D
/// model of thickness `thickness` (m) by least squares, each force being the pressure over
/// its tributary width (the mean spacing s of the loaded contacts): the amplitude is linear for each
/// (x_c, b); b is searched over [d/2, d + 2s] (d: the farthest loaded contact from x_c, s:
/// the mean spacing) on a grid and by golden section, x_c by golden section within half a
/// spacing of the force-weighted mean. Beside the fit, the half-width from the forces'
/// second moment and the peak pressure from the most loaded contact, which need none.
/// None with fewer than 3 contacts.
pub fn fit_line_profile(points: &[(f64, f64)], thickness: f64) -> Option<LineProfile> {
    let loaded: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.1 > 0.0).collect();
    if loaded.len() < 3 || thickness <= 0.0 {
        return None;
    }
    let total: f64 = loaded.iter().map(|p| p.1).sum();
    let mean = loaded.iter().map(|p| p.0 * p.1).sum::<f64>() / total;
    let (lo, hi) = loaded
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let spacing = (hi - lo) / (loaded.len() - 1) as f64;
    let fit = |centre: f64, b: f64| -> (f64, f64) {
        let shape: Vec<f64> = loaded
            .iter()
            .map(|p| tributary_mean(p.0 - centre, b, spacing))
            .collect();
        let gg: f64 = shape.iter().map(|g| g * g).sum();
        let amplitude =
            loaded.iter().zip(&shape).map(|(p, g)| p.1 * g).sum::<f64>() / gg.max(1e-300);
        let rss = loaded
            .iter()
            .zip(&shape)
            .map(|(p, g)| (p.1 - amplitude * g).powi(2))
            .sum();
        (rss, amplitude)
    };
    // the best half-width for a centre: a grid over [d/2, d + 2s], then golden section
    let best_width = |centre: f64| -> f64 {
        let farthest = loaded
            .iter()
            .map(|p| (p.0 - centre).abs())
            .fold(0.0, f64::max);
        let (a, b) = (0.5 * farthest, farthest + 2.0 * spacing);
        let grid = 60;
        let step = (b - a) / grid as f64;
        let start = (0..=grid)
            .map(|k| a + step * k as f64)
            .min_by(|x, y| fit(centre, *x).0.total_cmp(&fit(centre, *y).0))
            .unwrap_or(a);
        golden_min(|w| fit(centre, w).0, start - step, start + step, 40)
    };
    // the centre within half a spacing of the force-weighted mean (an off-grid centre
    // samples the profile unevenly, so the mean alone is biased)
    let centre = golden_min(
        |c| fit(c, best_width(c)).0,
        mean - 0.5 * spacing,
        mean + 0.5 * spacing,
        40,
    );
    let half_width = best_width(centre);
    let variance = loaded
        .iter()
        .map(|p| p.1 * (p.0 - mean).powi(2))
        .sum::<f64>()
        / total;
    let moment_half_width = 2.0 * (variance - spacing * spacing / 12.0).max(0.0).sqrt();
    let peak = loaded
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or_default();
    let peak_shape = tributary_mean(peak.0 - centre, moment_half_width, spacing);
    Some(LineProfile {
        centre,
        half_width,
        max_pressure: fit(centre, half_width).1 / (spacing * thickness),
        load: total / thickness,
        moment_half_width,
        peak_max_pressure: peak.1 / (spacing * thickness * peak_shape.max(1e-300)),
    })
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_equivalent_thickness_gives_the_line_contact_the_ball_peak_pressure() {
        // the TBC study's WC ball (R = 0.15 mm) on LZO, E* = 144.49 GPa, at 5 N: p0 ≈ 9.6 GPa
        let (r, e) = (1.5e-4, 144.49e9);
        let t = line_thickness_for_point_peak_pressure(5.0, r, e);
        let point = analyse(HertzGeometry::Point, 5.0, r, e, 0.28, None).max_pressure;
        let line = analyse(HertzGeometry::Line, 5.0 / t, r, e, 0.28, None).max_pressure;
        assert!((line / point - 1.0).abs() < 1e-12, "{line} vs {point}");
        assert!((point - 9.65e9).abs() < 0.05e9, "p0 = {point}");
        // P' = π R p0²/E* ≈ 3.0e5 N/m, so t ≈ 16 µm: far thinner than any disc model's
        assert!((t - 16.4e-6).abs() < 0.5e-6, "t = {t}");
        // t = P E*/(π R p0²) = π a / 3 with a the point contact's radius
        let a = analyse(HertzGeometry::Point, 5.0, r, e, 0.28, None).contact_radius;
        assert!((t / (std::f64::consts::PI * a / 3.0) - 1.0).abs() < 1e-12);
        // t ∝ P / p0² ∝ P^(1/3)
        let t25 = line_thickness_for_point_peak_pressure(25.0, r, e);
        assert!((t25 / t - 5f64.cbrt()).abs() < 1e-9);
    }

    use super::*;

    /// docs/VALIDATION.md HZ-3 and HZ-5: τ1 = 0.3146 p0 at 0.4742a (ν = 0.28), 0.3100 p0 at 0.4809a
    /// (ν = 0.30); line: 0.3003 p0 at 0.7862b. Tolerance 1e-3 relative.
    #[test]
    fn analytic_subsurface_shear_maxima() {
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let (t, z) = point_max_shear(0.28);
        assert!(rel(t, 0.3146) < 1e-3 && rel(z, 0.4742) < 1e-3, "{t} {z}");
        let (t, z) = point_max_shear(0.30);
        assert!(rel(t, 0.3100) < 1e-3 && rel(z, 0.4809) < 1e-3, "{t} {z}");
        let (t, z) = line_max_shear();
        assert!(rel(t, 0.3003) < 1e-3 && rel(z, 0.7862) < 1e-3, "{t} {z}");
    }

    #[test]
    fn a_sampled_hertz_line_profile_gives_back_its_half_width_and_pressure() {
        // contacts every s = 20 µm under b = 6.3 s, p0 = 100 MPa, t = 1 mm, off-centre by s/3,
        // each carrying the pressure over its width
        let (s, t, b, p0, xc) = (20e-6, 1e-3, 6.3 * 20e-6, 1e8, 20e-6 / 3.0);
        let points: Vec<(f64, f64)> = (-10..=10)
            .map(|k| {
                let x = k as f64 * s;
                (x, p0 * tributary_mean(x - xc, b, s) * s * t)
            })
            .filter(|p| p.1 > 0.0)
            .collect();
        let fit = fit_line_profile(&points, t).unwrap();
        assert!((fit.half_width - b).abs() < 1e-3 * b, "{fit:?}");
        assert!((fit.max_pressure - p0).abs() < 1e-3 * p0, "{fit:?}");
        assert!((fit.moment_half_width - b).abs() < 1e-3 * b, "{fit:?}");
        assert!((fit.peak_max_pressure - p0).abs() < 1e-3 * p0, "{fit:?}");
        // Hertz's P' = π p0 b / 2: the widths tile the contact, so the sum is exact
        assert!((fit.load - std::f64::consts::PI * p0 * b / 2.0).abs() < 1e-9 * fit.load);
        assert!(fit_line_profile(&points[..2], t).is_none());
    }
}
