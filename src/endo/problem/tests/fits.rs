//! The model's once-per-state fits ([`MachFits`]) against the aerodynamic model itself.

use super::*;
use crate::endo::problem::aero_terms::{AlphaSlice, MachFits};

/// Bitwise equal to [`AeroModel::coefficients`] (so evaluating the fits once per state
/// changes no result), and the slice built from them equals [`AlphaSlice::new`]: Mach
/// numbers below 0, inside, at and beyond the clamp, alpha within +-1 rad. No fits for
/// the drag-only model.
#[test]
fn mach_fits_reproduce_the_coefficients_bitwise() {
    let aero = mission().vehicle.aero;
    let mut rng = Rng::new(41);
    for mach in [-0.1, 0.0, 0.3, 0.95, 1.0, 1.05, 2.5, 8.0, 10.0, 12.0] {
        let fits = MachFits::new(&aero, mach).expect("rational fits");
        for _ in 0..20 {
            let alpha = rng.range(-1.0, 1.0);
            assert_eq!(
                fits.coefficients(alpha),
                aero.coefficients(mach, alpha),
                "Ma {mach}, alpha {alpha}"
            );
        }
        let q = |c: &[(f64, f64); 3]| [c[0].0, c[1].0, c[2].0];
        let AlphaSlice::Quadratic { ca, cn } = AlphaSlice::new(&aero, mach) else {
            panic!("rational slice");
        };
        assert_eq!((q(&fits.ca), q(&fits.cn)), (ca, cn), "Ma {mach}");
    }
    assert!(MachFits::new(&AeroModel::DragOnly { cd: 0.3 }, 1.0).is_none());
}
