//! Tests of the aerodynamic models with the generic vehicle's fits (Appendix B).

use super::*;

fn fit(num_powers: &[u32], num: &[f64], den_powers: &[u32], den: &[f64]) -> RationalFit {
    RationalFit {
        num_powers: num_powers.to_vec(),
        num: num.to_vec(),
        den_powers: den_powers.to_vec(),
        den: den.to_vec(),
    }
}

/// The generic vehicle's aerodynamics: Eqs. 8.43-8.48 with Tables 8.1-8.6 of the
/// dissertation, digits as printed. Powers per equation: CA0 num/den 0,2,4,6,8;
/// CA1 num 0-3, den 0-4; CA2 num 0,2,4,6, den 0,2,4,6,8; CN0 num 0,2,..,8,
/// den 0,2,..,10; CN1 num/den 0-4; CN2 num/den 0,2,4,6,8. The 1.0 leading each
/// denominator is the power-0 term.
pub(crate) fn appendix_b() -> RationalAero {
    const EVEN8: [u32; 5] = [0, 2, 4, 6, 8];
    RationalAero {
        ca0: fit(
            &EVEN8,
            &[
                0.1010592864758859,
                -0.2186411287691285,
                0.1879023305695819,
                -0.0134492220787003,
                0.0005239366811309632,
            ],
            &EVEN8,
            &[
                1.0,
                -1.809629011543758,
                1.131570470617568,
                -0.08187670371847496,
                0.003499549825499098,
            ],
        ),
        ca1: fit(
            &[0, 1, 2, 3],
            &[
                0.01926187139583902,
                -0.09687725414389853,
                0.1471612536592079,
                -0.08653678894400032,
            ],
            &[0, 1, 2, 3, 4],
            &[
                1.0,
                -0.8632704546296464,
                -0.9499624788780489,
                1.140044597003578,
                -0.02122149396723018,
            ],
        ),
        ca2: fit(
            &[0, 2, 4, 6],
            &[
                -1.797769381869679,
                2.663492763832283,
                -1.617484134981833,
                0.4322170386496278,
            ],
            &EVEN8,
            &[
                1.0,
                0.8381036894894706,
                -4.784623834773783,
                4.475980905367454,
                -0.03133200766859341,
            ],
        ),
        cn0: fit(
            &EVEN8,
            &[
                -0.0090158196512648,
                0.001045713148113318,
                0.02336573885129189,
                -0.01508418544783309,
                -0.0001762259660626334,
            ],
            &[0, 2, 4, 6, 8, 10],
            &[
                1.0,
                -2.179931511018316,
                1.207747452517017,
                -0.02035845638427871,
                0.008570275516577088,
                -4.792601856211596E-05,
            ],
        ),
        cn1: fit(
            &[0, 1, 2, 3, 4],
            &[
                3.21370924619896,
                -7.328396710343143,
                5.202293616611917,
                -1.311598265049908,
                0.3032775500891213,
            ],
            &[0, 1, 2, 3, 4],
            &[
                1.0,
                -2.368241505760232,
                2.001633239908113,
                -0.9027717479903558,
                0.2899494505209796,
            ],
        ),
        cn2: fit(
            &EVEN8,
            &[
                -0.1248559946329345,
                0.1381688043251729,
                -0.1438568443524675,
                0.04125285679220543,
                0.004449787780680164,
            ],
            &EVEN8,
            &[
                1.0,
                -2.151052418297249,
                1.300555404439784,
                -0.1359980584150335,
                0.01508798786996793,
            ],
        ),
        mach_clamp: 10.0,
    }
}

fn fits(a: &RationalAero) -> [(&'static str, &RationalFit); 6] {
    [
        ("ca0", &a.ca0),
        ("ca1", &a.ca1),
        ("ca2", &a.ca2),
        ("cn0", &a.cn0),
        ("cn1", &a.cn1),
        ("cn2", &a.cn2),
    ]
}

/// |a - b| / max(|a|, |b|, floor).
fn rel_err(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}

/// Mach numbers for derivative checks: a coarse sweep plus a fine one through the
/// transonic dip of the denominators (0.9-1.1).
fn mach_grid() -> Vec<f64> {
    let mut m: Vec<f64> = (0..=19).map(|k| 0.05 + 0.5 * k as f64).collect();
    m.extend((0..=40).map(|k| 0.9 + 0.005 * k as f64));
    m
}

#[test]
fn appendix_b_validates() {
    appendix_b().validate().unwrap();
}

#[test]
fn values_match_an_exact_evaluation() {
    // Reference: the printed fits evaluated in exact rational arithmetic (Python
    // fractions) from the same f64 coefficients, rounded to 16 digits. Tolerance 1e-12:
    // f64 rounding of ~10 terms with a denominator no smaller than 0.007.
    let machs = [0.0, 0.8, 1.0, 2.0, 4.5];
    let reference: [[f64; 5]; 6] = [
        [
            1.010592864758859e-01,
            1.218342167627078e-01,
            2.356470207576473e-01,
            2.002435659832623e-01,
            1.458625769909442e-01,
        ],
        [
            1.926187139583902e-02,
            -3.025693221564981e-02,
            -5.560034231159663e-02,
            -6.537713717240895e-02,
            -7.28458676022106e-02,
        ],
        [
            -1.797769381869679e+00,
            -8.625661098389583e-01,
            -2.132952283671144e-01,
            5.158230592641998e-02,
            9.941250724435037e-02,
        ],
        [
            -9.0158196512648e-03,
            -2.885771316611675e-02,
            8.46197332602184e-03,
            -5.154043305590255e-02,
            -9.307980040137952e-02,
        ],
        [
            3.21370924619896e+00,
            3.096642863520093e+00,
            3.85452643872362e+00,
            2.208415310109543e+00,
            1.191345649488773e+00,
        ],
        [
            -1.248559946329345e-01,
            -6.817029564140228e-01,
            -2.967217169516343e+00,
            2.27832590773633e-01,
            5.448850468285459e-01,
        ],
    ];
    let aero = appendix_b();
    for ((name, f), row) in fits(&aero).into_iter().zip(reference) {
        for (m, want) in machs.into_iter().zip(row) {
            let got = f.value(m);
            assert!(
                rel_err(got, want, 0.0) < 1e-12,
                "{name}({m}) = {got:e}, want {want:e}"
            );
        }
    }
}

#[test]
fn values_are_plausible() {
    let aero = appendix_b();
    for k in 0..=300 {
        let m = 0.01 * k as f64;
        let ca0 = aero.ca0.value(m);
        // Zero-alpha axial force of a slender launcher: 0.09 subsonic, 0.27 transonic peak.
        assert!((0.05..0.5).contains(&ca0), "CA0({m}) = {ca0}");
        // Normal-force slope C_N_alpha of a slender body: 2 per rad from slender-body
        // theory, higher transonic.
        let cn1 = aero.cn1.value(m);
        assert!((0.5..6.0).contains(&cn1), "CN1({m}) = {cn1}");
        let c = aero.coefficients(m, 0.05);
        assert!(c.ca.is_finite() && c.cn.is_finite() && c.ca_mach.is_finite());
    }
}

#[test]
fn fit_slopes_match_central_differences() {
    // Five-point central difference, step 1e-5 in Mach: truncation h^4 f^(5) / 30 and
    // rounding ~eps |f| / h stay far below 1e-8 of the slopes even at the transonic dip
    // of the denominators (a 3-point difference with h = 1e-6 is off there by ~1e-6).
    // Tolerance 1e-7 relative, floor 1e-6 on the scale for slopes that pass through zero.
    let h = 1e-5;
    let aero = appendix_b();
    for (name, f) in fits(&aero) {
        for m in mach_grid() {
            let (_, slope) = f.value_and_slope(m);
            let fd = five_point(|x| f.value(x), m, h);
            let err = rel_err(slope, fd, 1e-6);
            assert!(
                err < 1e-7,
                "{name}' at Mach {m}: {slope:e} vs {fd:e} (rel {err:e})"
            );
        }
    }
}

/// Five-point central difference of `f` at `x` with step `h` (error O(h^4)).
fn five_point(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (f(x - 2.0 * h) - 8.0 * f(x - h) + 8.0 * f(x + h) - f(x + 2.0 * h)) / (12.0 * h)
}

/// Checks every partial of `model.coefficients` at (m, a) by five-point central
/// differences of step `h` (in Mach and in radians alike), tolerance `tol` relative
/// (floor 1e-6).
fn check_partials(model: &AeroModel, m: f64, a: f64, h: f64, tol: f64) {
    let c = model.coefficients(m, a);
    let dm = |g: fn(&AeroCoefficients) -> f64| five_point(|x| g(&model.coefficients(x, a)), m, h);
    let da = |g: fn(&AeroCoefficients) -> f64| five_point(|x| g(&model.coefficients(m, x)), a, h);
    let rows = [
        ("ca_mach", c.ca_mach, dm(|c| c.ca)),
        ("cn_mach", c.cn_mach, dm(|c| c.cn)),
        ("ca_alpha", c.ca_alpha, da(|c| c.ca)),
        ("cn_alpha", c.cn_alpha, da(|c| c.cn)),
        ("ca_alpha2", c.ca_alpha2, da(|c| c.ca_alpha)),
        ("cn_alpha2", c.cn_alpha2, da(|c| c.cn_alpha)),
        ("ca_mach_alpha", c.ca_mach_alpha, dm(|c| c.ca_alpha)),
        ("cn_mach_alpha", c.cn_mach_alpha, dm(|c| c.cn_alpha)),
    ];
    for (name, analytic, fd) in rows {
        let err = rel_err(analytic, fd, 1e-6);
        assert!(
            err < tol,
            "{name} at Mach {m}, alpha {a}: {analytic:e} vs {fd:e} (rel {err:e})"
        );
    }
}

#[test]
fn coefficient_partials_match_central_differences() {
    // Same step as the fit slopes (the alpha dependence is quadratic, so its differences
    // are exact up to rounding). Tolerance 1e-6: cn_mach_alpha = CN1' + 2 CN2' alpha
    // cancels near Mach 0.96 (terms O(10), sum O(0.01)), which costs digits.
    let model = AeroModel::Rational(appendix_b());
    for m in mach_grid() {
        for a in [-0.2, -0.03, 0.0, 0.04, 0.25] {
            check_partials(&model, m, a, 1e-5, 1e-6);
        }
    }
}

#[test]
fn mach_is_clamped_to_zero_and_ten() {
    let aero = appendix_b();
    let at_ten = aero.coefficients(10.0, 0.1);
    for m in [10.5, 25.0, 1e6] {
        let c = aero.coefficients(m, 0.1);
        assert_eq!(
            (c.ca, c.cn, c.ca_alpha, c.cn_alpha),
            (at_ten.ca, at_ten.cn, at_ten.ca_alpha, at_ten.cn_alpha)
        );
        assert_eq!(
            (c.ca_mach, c.cn_mach, c.ca_mach_alpha, c.cn_mach_alpha),
            (0.0, 0.0, 0.0, 0.0)
        );
    }
    // Inside the clamp the slope is the fit's (nonzero at Ma = 10 for CA0).
    assert!(at_ten.ca_mach != 0.0);
    let at_zero = aero.coefficients(0.0, 0.1);
    let below = aero.coefficients(-0.3, 0.1);
    assert_eq!((below.ca, below.cn), (at_zero.ca, at_zero.cn));
    assert_eq!((below.ca_mach, below.cn_mach), (0.0, 0.0));
    // CA1 has odd powers, so its slope at 0 is nonzero and must be reported there.
    assert!(at_zero.ca_mach != 0.0);
}

#[test]
fn drag_only_acts_against_the_relative_velocity() {
    let cd = 0.3;
    let model = AeroModel::DragOnly { cd };
    // Body frame in a plane: 1_b = x, 1_n = y; 1_Vr = cos(a) 1_b - sin(a) 1_n (docs/model.md).
    for a in [-0.7, -0.1, 0.0, 0.2, 1.3] {
        let c = model.coefficients(0.8, a);
        // Force per q S: -C_A 1_b + C_N 1_n must equal -cd 1_Vr.
        let force = (-c.ca, c.cn);
        let want = (-cd * a.cos(), cd * a.sin());
        assert!((force.0 - want.0).abs() < 1e-15 && (force.1 - want.1).abs() < 1e-15);
        assert!(((c.ca * c.ca + c.cn * c.cn).sqrt() - cd).abs() < 1e-15);
        assert_eq!(
            (c.ca_mach, c.cn_mach, c.ca_mach_alpha, c.cn_mach_alpha),
            (0.0, 0.0, 0.0, 0.0)
        );
        // Step 1e-3 rad: truncation |C| h^4 / 30 ~ 1e-14; rounding ~16 eps |C| / (12 h)
        // ~ 1e-13, which the 1e-6 floor turns into 1e-7 for the zero Mach partials.
        check_partials(&model, 0.8, a, 1e-3, 1e-6);
    }
}

#[test]
fn validate_rejects_bad_fits() {
    let good = appendix_b();
    let mut bad = good.clone();
    bad.ca1.num.pop();
    assert!(bad
        .validate()
        .unwrap_err()
        .starts_with("ca1: num: 3 coefficients but 4 powers"));
    let mut bad = good.clone();
    bad.cn2.den.clear();
    bad.cn2.den_powers.clear();
    assert!(bad.validate().unwrap_err().contains("cn2: den: empty"));
    // 1 - Ma/3 vanishes at Ma = 3 and is negative beyond.
    let mut bad = good.clone();
    bad.ca2 = fit(&[0], &[1.0], &[0, 1], &[1.0, -1.0 / 3.0]);
    let msg = bad.validate().unwrap_err();
    assert!(msg.starts_with("ca2: denominator"), "{msg}");
    let mut bad = good.clone();
    bad.cn0.num[2] = f64::NAN;
    assert!(bad.validate().unwrap_err().contains("must be finite"));
    let mut bad = good.clone();
    bad.mach_clamp = 0.0;
    assert!(bad.validate().unwrap_err().contains("mach_clamp"));
    assert!(AeroModel::DragOnly { cd: -0.1 }.validate().is_err());
    assert!(AeroModel::DragOnly { cd: 0.2 }.validate().is_ok());
    // A NaN clamp must not panic in evaluation either.
    let mut nan = good;
    nan.mach_clamp = f64::NAN;
    let _ = nan.coefficients(1.0, 0.0);
    // A NaN Mach number propagates instead of reading as Mach 0.
    assert!(appendix_b().coefficients(f64::NAN, 0.0).ca.is_nan());
}

/// The truth model's [`AeroModel::forces`] is bitwise the (C_A, C_N) of
/// [`AeroModel::coefficients`] and its C_N,alpha at alpha = 0, for both models, at Mach
/// numbers inside and beyond the clamp and angles of either sign.
#[test]
fn forces_equal_coefficients_bitwise() {
    let models = [
        AeroModel::Rational(appendix_b()),
        AeroModel::DragOnly { cd: 0.3 },
    ];
    let mut machs = mach_grid();
    machs.extend([0.0, 12.0, 30.0]);
    for model in &models {
        for &m in &machs {
            for alpha in [-0.3, -0.01, 0.0, 0.02, 0.2] {
                let c = model.coefficients(m, alpha);
                let (ca, cn, cn_alpha0) = model.forces(m, alpha);
                assert_eq!(ca.to_bits(), c.ca.to_bits(), "ca at Ma {m}, alpha {alpha}");
                assert_eq!(cn.to_bits(), c.cn.to_bits(), "cn at Ma {m}, alpha {alpha}");
                let z = model.coefficients(m, 0.0).cn_alpha;
                assert_eq!(cn_alpha0.to_bits(), z.to_bits(), "cn_alpha(0) at Ma {m}");
            }
        }
    }
}

#[test]
fn axial_at_zero_alpha_is_bitwise_the_forces_entry() {
    // The pitch-program guess asks for C_A(Ma, 0) alone: the same bits as `forces`, inside
    // the fits' range, at and past the clamp, and at Mach 0.
    let models = [
        AeroModel::Rational(appendix_b()),
        AeroModel::DragOnly { cd: 0.3 },
    ];
    let mut machs = mach_grid();
    machs.extend([0.0, 9.99, 10.0, 12.5, -1.0]);
    for model in &models {
        for &m in &machs {
            let full = model.forces(m, 0.0).0;
            let alone = model.axial_at_zero_alpha(m);
            assert_eq!(
                full.to_bits(),
                alone.to_bits(),
                "Mach {m}: {full} vs {alone}"
            );
        }
    }
}
