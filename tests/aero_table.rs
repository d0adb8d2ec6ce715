//! The aerodynamic table model (`model = "table"`): the generic vehicle's table is a sample
//! of the Appendix B fits (written by this file, `ASCENT_WRITE_AERO_TABLE=1 cargo test
//! --release --test aero_table`), its coefficients and their derivatives, and the plans it
//! gives against the fits'.

mod common;
use ascent::app::plan::plan;
use ascent::mission::load_vehicle;
use ascent::model::aero::AeroModel;
use std::path::PathBuf;

fn path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Mach 0 to 10 by 0.02 (the fits are clamped at 10: the table's constant extension
/// past its last Mach number is the same rule), alpha -10 to 10 deg by 5 deg.
fn sample_csv() -> String {
    let fits = load_vehicle(&path("missions/vehicles/generic.toml"), &[])
        .unwrap()
        .aero;
    let mut s = String::from(
        "# The generic vehicle's Appendix B fits (Eqs. 8.43-8.48, Tables 8.1-8.6) sampled on a\n\
         # Mach x alpha grid by tests/aero_table.rs (ASCENT_WRITE_AERO_TABLE=1 rewrites it).\n\
         mach,alpha_deg,ca,cn\n",
    );
    for i in 0..=500 {
        let mach = i as f64 * 0.02;
        for alpha_deg in [-10.0, -5.0, 0.0, 5.0, 10.0_f64] {
            let c = fits.coefficients(mach, alpha_deg.to_radians());
            s.push_str(&format!("{mach},{alpha_deg},{},{}\n", c.ca, c.cn));
        }
    }
    s
}

#[test]
fn the_shipped_table_is_the_sample_of_the_fits() {
    let file = path("missions/vehicles/generic-aero.csv");
    let want = sample_csv();
    if std::env::var("ASCENT_WRITE_AERO_TABLE").is_ok() {
        std::fs::write(&file, &want).unwrap();
    }
    let have = std::fs::read_to_string(&file).unwrap();
    assert!(
        have == want,
        "missions/vehicles/generic-aero.csv is not the sample of the fits"
    );
}

#[test]
fn table_coefficients_follow_the_fits_and_their_derivatives_central_differences() {
    let fits = load_vehicle(&path("missions/vehicles/generic.toml"), &[])
        .unwrap()
        .aero;
    let table = load_vehicle(&path("missions/vehicles/generic-table.toml"), &[])
        .unwrap()
        .aero;
    assert!(matches!(table, AeroModel::Table(_)));
    let (mut worst_value, mut worst_slope) = (0.0_f64, 0.0_f64);
    for i in 0..400 {
        let mach = 0.013 + i as f64 * 0.0249;
        for alpha_deg in [-7.0, -1.0, 0.0, 3.0, 8.0_f64] {
            let a = alpha_deg.to_radians();
            let (t, f) = (table.coefficients(mach, a), fits.coefficients(mach, a));
            worst_value = worst_value
                .max((t.ca - f.ca).abs())
                .max((t.cn - f.cn).abs());
            worst_slope = worst_slope.max((t.cn_mach - f.cn_mach).abs());
            // Analytic partials of the table against central differences of the table.
            let (hm, ha) = (1e-6, 1e-6);
            let cm = |m: f64, al: f64| table.coefficients(m, al);
            let (p, q) = (cm(mach + hm, a), cm(mach - hm, a));
            let (r, s) = (cm(mach, a + ha), cm(mach, a - ha));
            let close = |an: f64, fd: f64, what: &str| {
                assert!(
                    (an - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                    "Ma {mach} alpha {alpha_deg}: {what} analytic {an} central {fd}"
                )
            };
            close(t.ca_mach, (p.ca - q.ca) / (2.0 * hm), "dCA/dMa");
            close(t.cn_mach, (p.cn - q.cn) / (2.0 * hm), "dCN/dMa");
            close(t.ca_alpha, (r.ca - s.ca) / (2.0 * ha), "dCA/dalpha");
            close(t.cn_alpha, (r.cn - s.cn) / (2.0 * ha), "dCN/dalpha");
            close(
                t.ca_alpha2,
                (r.ca_alpha - s.ca_alpha) / (2.0 * ha),
                "d2CA/dalpha2",
            );
            close(
                t.cn_mach_alpha,
                (p.cn_alpha - q.cn_alpha) / (2.0 * hm),
                "d2CN/dMa dalpha",
            );
            close(
                t.ca_mach_alpha,
                (p.ca_alpha - q.ca_alpha) / (2.0 * hm),
                "d2CA/dMa dalpha",
            );
        }
    }
    // Measured: values within 1.6e-4 (worst at Ma 0.93-0.98, alpha -7 deg, where the fits
    // turn fastest), dCN/dMa within 0.084 of the fits (the spline of a sample at 0.02 steps).
    println!("worst |table - fits|: value {worst_value:e}, dCN/dMa {worst_slope:e}");
    assert!(worst_value < 1e-3, "{worst_value}");
    // Past the grid: constant, slopes 0 (the clamp of the fits).
    let (a, b) = (table.coefficients(12.0, 0.1), table.coefficients(10.0, 0.1));
    assert_eq!((a.ca, a.cn), (b.ca, b.cn));
    assert_eq!((a.ca_mach, a.cn_mach), (0.0, 0.0));
}

#[test]
fn table_plans_agree_with_the_fits() {
    // Mission 3 at 185.2 km, q-limit off, FD: the generic vehicle with the fits and with
    // the table sampled from them.
    let set = ["endo.solver=fd", "endo.q_limit=false"];
    let fits = plan(&common::mission("ch6-m3", &set))
        .expect("fits plan")
        .summary;
    let mut with_table: Vec<&str> = set.to_vec();
    with_table.push("vehicle.aero={ model = \"table\", table_csv = \"generic-aero.csv\" }");
    let table = plan(&common::mission("ch6-m3", &with_table))
        .expect("table plan")
        .summary;
    let rel = (table.final_mass_kg - fits.final_mass_kg).abs() / fits.final_mass_kg;
    println!(
        "fits {} kg, table {} kg, {:.2e}",
        fits.final_mass_kg, table.final_mass_kg, rel
    );
    assert!(
        rel < 1e-4,
        "fits {} kg, table {} kg",
        fits.final_mass_kg,
        table.final_mass_kg
    );
}
