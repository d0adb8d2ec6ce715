//! Tables 6.6-6.8 on a real mission profile: K_max, K_min and K_avg of the first costate
//! sweep (Eq. 5.11, each node started from its neighbour as in the dissertation's first
//! round) with each nodal relaxation of Sec. 5.2.4, at 100, 60 and 40 nodes, along the
//! converged atmospheric trajectory of Mission 3 at 185.2 km (FD plan, q-limit off; the
//! dissertation's trajectory is not given beyond "an endo-atmospheric trajectory").
//!
//! Pinned: the rules without a Jacobian exactly; the Jacobian rules (Spectral Radius,
//! Matrix Norm, Full Matrix) to +-2 in K_max / K_min and +-1 in K_avg, since the heads-up
//! Jacobian is taken by central differences for now (errors ~1e-8) and an analytic one
//! moves Theta, and with it a few iterations, at that level.
//!
//! Against the dissertation (measured K_max / K_min / K_avg, tables in brackets):
//! - Matrix Norm 45/7/20.8, 64/9/28.3, 89/11/37.4 at 100/60/40 nodes (32/6/19, 51/15/36,
//!   81/18/50): the same size and the same growth as the nodes get fewer; asserted:
//!   K_avg within a factor 1.5 of the table's.
//! - The original iteration converges at every node here, 16/5/9.6 to 44/6/17.1 (the
//!   dissertation's fails at node 55 of 60 and node 39 of 40): on this trajectory the
//!   nodal maps contract (|G| < 1) everywhere, and faster than Matrix Norm makes them.
//! - Direct Proportion equals the original iteration: its theta of Eq. 5.36 stays 1 while
//!   the iteration contracts faster than c = 0.9 (the dissertation's 111-121 average
//!   must come from another rule for theta, which it does not give).
//! - Full Matrix (not in the dissertation; Newton on each node) needs 3-4.
//!   Asserted for every rule: K_avg grows as the nodes get fewer (Sec. 6.3.1, last
//!   conclusion).

use crate::endo::bvp::{split, Half};
use crate::endo::nodal::{costate_sweep, NodeSettings, ThetaUpdate};
use crate::endo::relax::{Mat6, Relaxation};
use crate::junction::{plan_from_liftoff, JunctionInput};
use crate::mission::load_mission;
use std::path::PathBuf;

/// (nodes, rule, (K_max, K_min, K_avg) or None when a node fails).
type Row = (usize, &'static str, Option<(usize, usize, f64)>);

fn table() -> Vec<Row> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("missions/ch6-m3.toml");
    let mut rows = Vec::new();
    for n in [100, 60, 40] {
        let ov: Vec<String> = ["endo.solver=fd", "endo.q_limit=false"]
            .iter()
            .map(|s| s.to_string())
            .chain([format!("endo.nodes={n}")])
            .collect();
        let mission = load_mission(&path, &ov).expect("shipped mission");
        let input = JunctionInput::from_mission(&mission);
        let plan = plan_from_liftoff(&input, &input.options).expect("FD plans Mission 3");
        let (x, p_plan): (Vec<Half>, Vec<Half>) = plan.nodes.iter().map(split).unzip();
        for relax in [
            Relaxation::DirectProportion { c: 0.9 },
            Relaxation::SpectralRadius,
            Relaxation::MatrixNorm,
            Relaxation::None,
            Relaxation::FullMatrix,
        ] {
            let s = NodeSettings {
                relax,
                update: ThetaUpdate::EveryIteration,
                tol: 1e-13,
                max_iter: 300,
                newton_fallback: false,
            };
            let mut p = p_plan.clone();
            let mut k = vec![0; n];
            let mut cache: Vec<Option<Mat6>> = vec![None; n + 1];
            let sweep = costate_sweep(
                &plan.model,
                &plan.boundary,
                &x,
                &mut p,
                false,
                &s,
                &mut cache,
                Some(&mut k),
            );
            let stats = sweep.ok().map(|_| {
                let avg = k.iter().sum::<usize>() as f64 / n as f64;
                let max = *k.iter().max().expect("nodes");
                let min = *k.iter().min().expect("nodes");
                (max, min, (avg * 10.0).round() / 10.0)
            });
            println!("N = {n:3} {:18} {stats:?}", relax.name());
            rows.push((n, relax.name(), stats));
        }
    }
    rows
}

#[test]
fn mission_3_k_statistics_pinned() {
    let got = table();
    let expected: Vec<Row> = vec![
        (100, "direct-proportion", Some((16, 5, 9.6))),
        (100, "spectral-radius", Some((17, 5, 10.6))),
        (100, "matrix-norm", Some((45, 7, 20.8))),
        (100, "none", Some((16, 5, 9.6))),
        (100, "full-matrix", Some((4, 2, 3.1))),
        (60, "direct-proportion", Some((24, 6, 12.4))),
        (60, "spectral-radius", Some((23, 6, 12.9))),
        (60, "matrix-norm", Some((64, 9, 28.3))),
        (60, "none", Some((24, 6, 12.4))),
        (60, "full-matrix", Some((4, 2, 3.4))),
        (40, "direct-proportion", Some((44, 6, 17.1))),
        (40, "spectral-radius", Some((29, 6, 15.5))),
        (40, "matrix-norm", Some((89, 11, 37.4))),
        (40, "none", Some((44, 6, 17.1))),
        (40, "full-matrix", Some((4, 3, 3.5))),
    ];
    assert_eq!(got.len(), expected.len());
    for (g, e) in got.iter().zip(&expected) {
        assert_eq!((g.0, g.1), (e.0, e.1));
        match (g.2, e.2) {
            (Some(a), Some(b)) if g.1 == "direct-proportion" || g.1 == "none" => {
                assert_eq!(a, b, "{g:?}")
            }
            (Some(a), Some(b)) => assert!(
                a.0.abs_diff(b.0) <= 2 && a.1.abs_diff(b.1) <= 2 && (a.2 - b.2).abs() <= 1.0,
                "{g:?} vs {e:?}"
            ),
            (None, None) => {}
            _ => panic!("{g:?} vs {e:?}"),
        }
    }
    let avg = |n: usize, rule: &str| {
        got.iter()
            .find(|r| r.0 == n && r.1 == rule)
            .and_then(|r| r.2)
            .map_or(f64::NAN, |s| s.2)
    };
    for (n, table) in [(100, 19.0), (60, 36.0), (40, 50.0)] {
        let ratio = avg(n, "matrix-norm") / table;
        assert!((1.0 / 1.5..1.5).contains(&ratio), "N = {n}: {ratio}");
    }
    for rule in [
        "direct-proportion",
        "spectral-radius",
        "matrix-norm",
        "none",
        "full-matrix",
    ] {
        assert!(
            avg(100, rule) < avg(60, rule) && avg(60, rule) < avg(40, rule),
            "{rule}"
        );
    }
}
