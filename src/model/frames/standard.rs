//! The model's ECI state in frames other tools know. The chain (docs/output-format.md,
//! "Frames"):
//!
//! ```text
//! ECI (X through Greenwich at lift-off) --R3(omega_E t)--> ECEF (= ITRF under the model:
//! a sphere turning at omega_E about Z, no polar motion) = PEF --GAST, N, P--> EME2000
//! --B^T--> GCRF
//! ```
//!
//! The first step is exact under the model and needs no epoch; the others need the
//! lift-off epoch ([`LiftoffEpoch`]) and are as accurate as [`super::earth_orientation`]
//! states.

use super::earth_orientation::{earth_fixed_to_inertial, frame_bias, pef_to_j2000, rot3};
use super::epoch::LiftoffEpoch;
use nalgebra::Vector3;

/// A frame a trajectory can be exported in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StandardFrame {
    /// Earth-fixed: the model's rotating Earth (CCSDS name `ITRF2000`; no polar motion).
    Ecef,
    /// Mean equator and equinox of J2000.0 (FK5, IAU 1976/1980 reduction).
    Eme2000,
    /// Geocentric celestial reference frame (EME2000 with the frame bias).
    Gcrf,
}

impl StandardFrame {
    pub const ALL: [StandardFrame; 3] = [Self::Ecef, Self::Eme2000, Self::Gcrf];

    /// The REF_FRAME value of the CCSDS navigation data messages.
    pub fn ccsds_name(self) -> &'static str {
        match self {
            Self::Ecef => "ITRF2000",
            Self::Eme2000 => "EME2000",
            Self::Gcrf => "GCRF",
        }
    }

    /// Whether the states themselves depend on the lift-off epoch (the inertial frames
    /// do: Earth's orientation at lift-off; the Earth-fixed one does not).
    pub fn states_need_epoch(self) -> bool {
        !matches!(self, Self::Ecef)
    }
}

/// ECI -> ECEF under the model: r_F = R3(omega t) r, v_F = R3(omega t)(v - omega x r).
pub fn eci_to_ecef(
    t_s: f64,
    omega_rad_s: f64,
    r: &Vector3<f64>,
    v: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let m = rot3(omega_rad_s * t_s);
    let w = Vector3::new(0.0, 0.0, omega_rad_s);
    (m * r, m * (v - w.cross(r)))
}

/// The ECI state at `t_s` after lift-off in `frame`. `None` when the frame needs the
/// epoch and there is none.
pub fn eci_to_frame(
    frame: StandardFrame,
    t_s: f64,
    omega_rad_s: f64,
    epoch: Option<&LiftoffEpoch>,
    r: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let (rf, vf) = eci_to_ecef(t_s, omega_rad_s, r, v);
    if frame == StandardFrame::Ecef {
        return Some((rf, vf));
    }
    let m = pef_to_j2000(epoch?.time_args(t_s));
    let m = match frame {
        StandardFrame::Gcrf => frame_bias().transpose() * m,
        _ => m,
    };
    Some(earth_fixed_to_inertial(&m, omega_rad_s, &rf, &vf))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ecef_is_the_rotating_frame() {
        let omega: f64 = 7.2921159e-5;
        // A point at rest on the equator at Greenwich stays put in ECEF with zero velocity.
        let r0: f64 = 6378137.0;
        for t in [0.0, 100.0, 5000.0] {
            let th: f64 = omega * t;
            let r = Vector3::new(r0 * th.cos(), r0 * th.sin(), 0.0);
            let v = Vector3::new(0.0, 0.0, omega).cross(&r);
            let (rf, vf) = eci_to_ecef(t, omega, &r, &v);
            assert!((rf - Vector3::new(r0, 0.0, 0.0)).norm() < 1e-6, "{rf:?}");
            assert!(vf.norm() < 1e-9, "{vf:?}");
        }
    }

    #[test]
    fn inertial_frames_need_the_epoch_and_preserve_lengths() {
        let (r, v) = (
            Vector3::new(6.5e6, 1.0e5, 2.0e6),
            Vector3::new(-100.0, 7400.0, 900.0),
        );
        assert!(eci_to_frame(StandardFrame::Gcrf, 10.0, 7.2921159e-5, None, &r, &v).is_none());
        assert!(eci_to_frame(StandardFrame::Ecef, 10.0, 7.2921159e-5, None, &r, &v).is_some());
        let e = LiftoffEpoch::parse("2026-06-01T12:00:00Z", 0.0).unwrap();
        for f in [StandardFrame::Eme2000, StandardFrame::Gcrf] {
            let (ri, vi) = eci_to_frame(f, 10.0, 7.2921159e-5, Some(&e), &r, &v).unwrap();
            assert!((ri.norm() - r.norm()).abs() < 1e-6);
            // Inertial speed is preserved: the chain rotates the model's inertial velocity.
            assert!(
                (vi.norm() - v.norm()).abs() < 1e-9,
                "{} {}",
                vi.norm(),
                v.norm()
            );
        }
    }
}
