//! What the sheet of `ascent plot` shows: the panels of Figs. 6.1-6.6 (one quantity each,
//! the two of a figure side by side), their axes, and how a quantity is taken from a run.

use super::run::Run;

/// A plotted quantity: a profile column times a scale, or a derived ground-track angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// Time from lift-off (s), the `t_s` column.
    Time,
    /// A profile column times `scale` (e.g. m -> km).
    Column { name: &'static str, scale: f64 },
    /// Geocentric latitude asin(z / |r|) (deg).
    Latitude,
    /// Earth-fixed longitude atan2(y, x) - omega_E t (deg; X_I is through Greenwich at
    /// t = 0, Sec. 3.3.1), unwrapped so the track is continuous.
    Longitude,
}

/// One panel: title, axes and what is drawn on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    pub title: &'static str,
    pub x: Quantity,
    pub x_label: &'static str,
    pub y: Quantity,
    pub y_label: &'static str,
    /// Draw the dynamic-pressure limit (kPa) as a horizontal line when one is known.
    pub q_limit: bool,
}

const fn timed(
    title: &'static str,
    name: &'static str,
    scale: f64,
    y_label: &'static str,
) -> Panel {
    Panel {
        title,
        x: Quantity::Time,
        x_label: "t (s)",
        y: Quantity::Column { name, scale },
        y_label,
        q_limit: false,
    }
}

/// Columns of the sheet.
pub const COLUMNS: usize = 2;

/// The panels in reading order, [`COLUMNS`] to a row: ground track (Fig. 6.1) beside the
/// dynamic pressure and its limit (Fig. 6.6), then altitude and inertial velocity
/// (Fig. 6.2), flight-path angle and angle of attack (Fig. 6.3), pitch and yaw in the
/// launch frame (Fig. 6.4), throttle and axial acceleration (Fig. 6.5).
pub const SHEET: [Panel; 10] = [
    Panel {
        title: "Ground track",
        x: Quantity::Longitude,
        x_label: "longitude (deg)",
        y: Quantity::Latitude,
        y_label: "latitude (deg)",
        q_limit: false,
    },
    Panel {
        q_limit: true,
        ..timed("Dynamic pressure", "q_pa", 1e-3, "q (kPa)")
    },
    timed("Altitude", "altitude_m", 1e-3, "h (km)"),
    timed("Inertial velocity", "speed_mps", 1.0, "V (m/s)"),
    timed("Flight-path angle", "fpa_deg", 1.0, "gamma (deg)"),
    timed("Angle of attack", "alpha_deg", 1.0, "alpha (deg)"),
    timed("Pitch angle", "pitch_deg", 1.0, "theta (deg)"),
    timed("Yaw angle", "yaw_deg", 1.0, "psi (deg)"),
    timed("Throttle", "throttle", 1.0, "eta"),
    timed("Axial acceleration", "axial_accel_g", 1.0, "a (g)"),
];

/// The profile columns a quantity needs (for the "n/a" note).
pub fn needs(q: Quantity) -> &'static str {
    match q {
        Quantity::Time => "t_s",
        Quantity::Column { name, .. } => name,
        Quantity::Latitude | Quantity::Longitude => "x_m, y_m, z_m",
    }
}

/// The quantity's values along the run, or None when the profile lacks a column it needs.
/// `rotation_rad_s` is the planet's rotation rate (for longitudes).
pub fn values(run: &Run, q: Quantity, rotation_rad_s: f64) -> Option<Vec<f64>> {
    let p = &run.profile;
    match q {
        Quantity::Time => Some(p.t_s.clone()),
        Quantity::Column { name, scale } => p
            .column(name)
            .map(|c| c.iter().map(|v| v * scale).collect()),
        Quantity::Latitude | Quantity::Longitude => {
            let (x, y, z) = (p.column("x_m")?, p.column("y_m")?, p.column("z_m")?);
            let pts = x.iter().zip(y).zip(z).zip(&p.t_s);
            if q == Quantity::Latitude {
                return Some(
                    pts.map(|(((x, y), z), _)| {
                        (z / (x * x + y * y + z * z).sqrt()).asin().to_degrees()
                    })
                    .collect(),
                );
            }
            let raw: Vec<f64> = pts
                .map(|(((x, y), _), t)| (y.atan2(*x) - rotation_rad_s * t).to_degrees())
                .collect();
            Some(unwrap_deg(&raw))
        }
    }
}

/// Remove the 360-degree jumps of a longitude history; the first finite value is put in
/// [-180, 180).
pub fn unwrap_deg(raw: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(raw.len());
    let mut prev: Option<f64> = None;
    for &v in raw {
        if !v.is_finite() {
            out.push(v);
            continue;
        }
        let w = match prev {
            None => (v + 180.0).rem_euclid(360.0) - 180.0,
            Some(p) => p + ((v - p + 180.0).rem_euclid(360.0) - 180.0),
        };
        prev = Some(w);
        out.push(w);
    }
    out
}

/// Axis range of finite values (padded 5 %, never empty); `extra` values (a limit line)
/// are included.
pub fn range(series: &[&[f64]], extra: &[f64]) -> (f64, f64) {
    let all = series.iter().flat_map(|s| s.iter()).chain(extra);
    let (lo, hi) = all
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-9 * hi.abs().max(lo.abs()).max(1e-300) {
        0.05 * span
    } else {
        0.05 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(t_s: Vec<f64>, cols: &[(&str, Vec<f64>)]) -> Run {
        let columns = cols
            .iter()
            .map(|(n, c)| (n.to_string(), c.clone()))
            .collect();
        Run {
            label: "r".into(),
            mission: "m".into(),
            events: Vec::new(),
            profile: super::super::run::Profile::new(t_s, None, columns),
        }
    }

    #[test]
    fn ground_track_of_a_point_fixed_on_the_earth_stays_at_the_site() {
        // The launch site (28.5 deg, -80.6 deg) carried by the rotation for 0, 1 h, 6 h.
        let planet = crate::model::planet::Planet::default();
        let site = crate::model::planet::LaunchSite::default();
        let r0 = site.position_m(&planet);
        let t_s = vec![0.0, 3600.0, 21600.0];
        let rot = |t: f64| {
            nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Vector3::z_axis(),
                planet.rotation_rad_s * t,
            ) * r0
        };
        let rs: Vec<_> = t_s.iter().map(|&t| rot(t)).collect();
        let r = run(
            t_s,
            &[
                ("x_m", rs.iter().map(|r| r.x).collect()),
                ("y_m", rs.iter().map(|r| r.y).collect()),
                ("z_m", rs.iter().map(|r| r.z).collect()),
            ],
        );
        let lat = values(&r, Quantity::Latitude, planet.rotation_rad_s).unwrap();
        let lon = values(&r, Quantity::Longitude, planet.rotation_rad_s).unwrap();
        for k in 0..3 {
            assert!((lat[k] - 28.5).abs() < 1e-9, "{}", lat[k]);
            assert!((lon[k] + 80.6).abs() < 1e-9, "{}", lon[k]);
        }
        assert!(values(
            &r,
            Quantity::Column {
                name: "q_pa",
                scale: 1.0
            },
            0.0
        )
        .is_none());
    }

    #[test]
    fn unwrap_removes_jumps() {
        let u = unwrap_deg(&[170.0, 179.0, -179.0, -170.0, 540.0]);
        assert_eq!(u, vec![170.0, 179.0, 181.0, 190.0, 180.0]);
        assert_eq!(unwrap_deg(&[-190.0])[0], 170.0);
    }

    /// Ranges agree to 1e-12 (the padding is computed in floating point).
    fn close(got: (f64, f64), want: (f64, f64)) {
        assert!(
            (got.0 - want.0).abs() < 1e-12 && (got.1 - want.1).abs() < 1e-12,
            "{got:?} vs {want:?}"
        );
    }

    #[test]
    fn range_pads_and_handles_flat_and_empty() {
        close(range(&[&[0.0, 10.0]], &[]), (-0.5, 10.5));
        close(range(&[&[2.0, 2.0]], &[]), (1.9, 2.1));
        close(range(&[&[f64::NAN]], &[]), (0.0, 1.0));
        close(range(&[&[0.0, 1.0]], &[3.0]), (-0.15, 3.15));
    }

    #[test]
    fn every_time_panel_has_a_distinct_column() {
        let mut names: Vec<&str> = SHEET.iter().map(|p| needs(p.y)).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), SHEET.len());
        assert_eq!(SHEET.len() % COLUMNS, 0);
    }
}
