//! A vehicle described as its parts (`[[parts]]`: booster sets, stages, payload, fairing)
//! and the events that ignite, burn out and drop them, turned into the thrust segments the
//! solvers fly (Sec. 3.2: thrust and mass are prescribed functions of time).
//!
//! The timeline is laid at full (nominal) throttle: a part ignites at lift-off, at a time
//! or at another part's burnout, burns its propellant at the sum of its engines' mass
//! flows and burns out when it is gone. Every ignition, burnout and drop is an event; the
//! time between two events is one thrust segment, burning the sum of the burning parts'
//! thrusts and mass flows. At the end of a segment the parts dropped there leave their dry
//! mass (a dropped part must have burned out). Engines give `isp_s` or `mass_flow_kg_s`:
//! mdot = T / (g0 Isp), g0 = 9.80665 m/s^2; or the part gives `burn_time_s`
//! (mdot = propellant / burn time, the Isp = T t_b / (m_prop g0) convention). Under a
//! throttle (the q-limit law of Eqs. 3.39-3.42) a segment still ends when its propellant is
//! gone, so a boundary set by a time moves with the propellant flown.

use super::checks::{issue, join, non_negative, positive, table, Checked};
use super::raw::{RawBurn, RawEvent, RawPart};
use crate::model::units::G_STD_MPS2;
use crate::model::vehicle::{
    BackPressure, BurnLength, ConditionDrop, DropCondition, ThrustSegment, SAME_TIME_S,
};

/// When an event happens.
#[derive(Debug, Clone, Copy, PartialEq)]
enum When {
    Liftoff,
    Time(f64),
    /// At the burnout of part k.
    After(usize),
    /// At this part's own burnout.
    Burnout,
    Never,
    /// When a flight condition is met (a part without propellant): placed by the planner.
    Condition(DropCondition),
}

/// A checked part: totals over its `count` units.
#[derive(Debug, Clone)]
struct Part {
    name: String,
    dry_kg: f64,
    propellant_kg: f64,
    thrust_n: f64,
    mass_flow_kg_s: f64,
    back_pressure: Option<BackPressure>,
    ignite: When,
    drop: When,
    /// `drop` was not given: at burnout, except for a part burning to the end (it stays).
    drop_default: bool,
    free: bool,
    atmospheric: bool,
}

impl Part {
    fn burns(&self) -> bool {
        self.propellant_kg > 0.0
    }
}

/// What a part list turns into: the lift-off mass, the thrust segments and the drops left
/// to the planner.
pub(crate) struct Derived {
    pub liftoff_mass_kg: f64,
    pub segments: Vec<ThrustSegment>,
    /// Parts dropped at a flight condition, not in `segments` (the planner places them).
    pub condition_drops: Vec<ConditionDrop>,
}

/// The lift-off mass (kg), the thrust segments and the condition drops of `parts` (field
/// paths `parts[k]...`).
pub(crate) fn segments_from_parts(parts: &[RawPart]) -> Checked<Derived> {
    if parts.is_empty() {
        return Err(issue("parts", "expected at least one [[parts]] entry"));
    }
    let names: Vec<&str> = parts.iter().map(|p| p.name.as_str()).collect();
    let mut checked = Vec::with_capacity(parts.len());
    for (k, p) in parts.iter().enumerate() {
        let path = format!("parts[{k}]");
        if p.name.trim().is_empty() {
            return Err(issue(join(&path, "name"), "expected a non-empty part name"));
        }
        if let Some(j) = names[..k].iter().position(|n| *n == p.name) {
            return Err(issue(
                join(&path, "name"),
                format!("part name \"{}\" is already used by parts[{j}]", p.name),
            ));
        }
        checked.push(check_part(&path, p, &names)?);
    }
    let timeline = Timeline::lay(&checked)?;
    let liftoff_mass_kg = checked.iter().map(|p| p.dry_kg + p.propellant_kg).sum();
    let condition_drops = checked
        .iter()
        .filter_map(|p| match p.drop {
            When::Condition(condition) => Some(ConditionDrop {
                part: p.name.clone(),
                mass_kg: p.dry_kg,
                condition,
                placed_segment: None,
            }),
            _ => None,
        })
        .collect();
    Ok(Derived {
        liftoff_mass_kg,
        segments: timeline.segments(&checked)?,
        condition_drops,
    })
}

fn event(path: &str, raw: &Option<RawEvent>, names: &[&str], own: usize) -> Checked<Option<When>> {
    let Some(raw) = raw else { return Ok(None) };
    let expected = "expected \"liftoff\", \"burnout\", \"never\", { time_s = ... }, { after = \"part name\" }, { altitude_m = ... } or { dynamic_pressure_pa = ... }";
    match raw {
        RawEvent::Word(w) => match w.as_str() {
            "liftoff" => Ok(Some(When::Liftoff)),
            "burnout" => Ok(Some(When::Burnout)),
            "never" => Ok(Some(When::Never)),
            other => Err(issue(path, format!("{expected}, got \"{other}\""))),
        },
        RawEvent::At(at) => {
            let given = [
                at.time_s.is_some(),
                at.after.is_some(),
                at.altitude_m.is_some(),
                at.dynamic_pressure_pa.is_some(),
            ];
            if given.iter().filter(|g| **g).count() != 1 {
                return Err(issue(
                    path,
                    "give exactly one of time_s (s after lift-off), after (a part's name), altitude_m (m) and dynamic_pressure_pa (Pa)",
                ));
            }
            if let Some(t) = at.time_s {
                return Ok(Some(When::Time(non_negative(
                    &join(path, "time_s"),
                    t,
                    "s",
                )?)));
            }
            if let Some(h) = at.altitude_m {
                let h = positive(&join(path, "altitude_m"), h, "m")?;
                return Ok(Some(When::Condition(DropCondition::Altitude {
                    altitude_m: h,
                })));
            }
            if let Some(q) = at.dynamic_pressure_pa {
                let q = positive(&join(path, "dynamic_pressure_pa"), q, "Pa")?;
                return Ok(Some(When::Condition(DropCondition::DynamicPressure {
                    dynamic_pressure_pa: q,
                })));
            }
            let name = at.after.as_deref().unwrap_or_default();
            match names.iter().position(|n| *n == name) {
                Some(j) if j != own => Ok(Some(When::After(j))),
                Some(_) => Err(issue(
                    join(path, "after"),
                    "a part's event cannot wait for its own burnout here; use \"burnout\"",
                )),
                None => Err(issue(
                    join(path, "after"),
                    format!("expected the name of a part, got \"{name}\""),
                )),
            }
        }
    }
}

fn check_part(path: &str, p: &RawPart, names: &[&str]) -> Checked<Part> {
    let own = names
        .iter()
        .position(|n| *n == p.name)
        .unwrap_or(usize::MAX);
    let count = match p.count {
        Some(0) => return Err(issue(join(path, "count"), "expected a count >= 1, got 0")),
        Some(c) => c as f64,
        None => 1.0,
    };
    let dry = non_negative(&join(path, "dry_mass_kg"), p.dry_mass_kg, "kg")? * count;
    let prop = non_negative(
        &join(path, "propellant_kg"),
        p.propellant_kg.unwrap_or(0.0),
        "kg",
    )? * count;
    let ignite = event(&join(path, "ignite"), &p.ignite, names, own)?;
    let drop = event(&join(path, "drop"), &p.drop, names, own)?;
    if prop == 0.0 {
        for (key, given) in [
            ("engines", p.engines.is_some()),
            ("burn_time_s", p.burn_time_s.is_some()),
            ("ignite", p.ignite.is_some()),
            ("burn", p.burn.is_some()),
        ] {
            if given {
                return Err(issue(
                    join(path, key),
                    format!("{key} belongs to a part with propellant_kg > 0"),
                ));
            }
        }
        let drop = match drop {
            None | Some(When::Never) => When::Never,
            Some(w @ (When::Time(_) | When::After(_) | When::Condition(_))) => w,
            Some(_) => {
                return Err(issue(
                    join(path, "drop"),
                    "a part without propellant drops \"never\", at { time_s = ... }, { after = \"part name\" }, { altitude_m = ... } or { dynamic_pressure_pa = ... }",
                ))
            }
        };
        return Ok(Part {
            name: p.name.clone(),
            dry_kg: dry,
            propellant_kg: 0.0,
            thrust_n: 0.0,
            mass_flow_kg_s: 0.0,
            back_pressure: None,
            ignite: When::Never,
            drop,
            drop_default: false,
            free: false,
            atmospheric: false,
        });
    }
    let engines = match &p.engines {
        Some(e) if !e.is_empty() => e,
        _ => {
            return Err(issue(
                join(path, "engines"),
                "a part with propellant needs at least one [[parts.engines]] entry",
            ))
        }
    };
    let mut thrust = 0.0;
    let mut flow = 0.0;
    let mut bp: Option<BackPressure> = None;
    for (k, e) in engines.iter().enumerate() {
        let ep = format!("{path}.engines[{k}]");
        let n = match e.count {
            Some(0) => return Err(issue(join(&ep, "count"), "expected a count >= 1, got 0")),
            Some(c) => c as f64,
            None => 1.0,
        } * count;
        let t = positive(&join(&ep, "vacuum_thrust_n"), e.vacuum_thrust_n, "N")?;
        thrust += n * t;
        match (e.isp_s, e.mass_flow_kg_s, p.burn_time_s) {
            (Some(isp), None, None) => {
                flow += n * t / (positive(&join(&ep, "isp_s"), isp, "s")? * G_STD_MPS2)
            }
            (None, Some(m), None) => {
                flow += n * positive(&join(&ep, "mass_flow_kg_s"), m, "kg/s")?
            }
            (None, None, Some(_)) => {}
            (None, None, None) => {
                return Err(issue(
                    &ep,
                    "give the engine's isp_s (s) or mass_flow_kg_s (kg/s), or the part's burn_time_s",
                ))
            }
            (_, _, Some(_)) => {
                return Err(issue(
                    join(path, "burn_time_s"),
                    "burn_time_s sets the mass flow: give it or the engines' isp_s / mass_flow_kg_s, not both",
                ))
            }
            (Some(_), Some(_), None) => {
                return Err(issue(
                    join(&ep, "mass_flow_kg_s"),
                    "give exactly one of isp_s and mass_flow_kg_s, not both",
                ))
            }
        }
        if let Some(b) = &e.back_pressure {
            let bpp = join(&ep, "back_pressure");
            table(
                &bpp,
                "altitude_m",
                &b.altitude_m,
                2,
                &[("delta_thrust_n", &b.delta_thrust_n)],
            )?;
            let scaled: Vec<f64> = b.delta_thrust_n.iter().map(|d| d * n).collect();
            bp = Some(add_back_pressure(&bpp, bp, &b.altitude_m, &scaled)?);
        }
    }
    if let Some(tb) = p.burn_time_s {
        flow = prop / positive(&join(path, "burn_time_s"), tb, "s")?;
    }
    let ignite =
        match ignite {
            None | Some(When::Liftoff) => When::Liftoff,
            Some(w @ (When::Time(_) | When::After(_))) => w,
            Some(_) => return Err(issue(
                join(path, "ignite"),
                "a part ignites at \"liftoff\", at { time_s = ... } or { after = \"part name\" }",
            )),
        };
    if let Some(When::Condition(_)) = drop {
        return Err(issue(
            join(path, "drop"),
            "a drop at an altitude or dynamic pressure is for a part without propellant (a fairing); a part with propellant drops at \"burnout\", { time_s = ... } or { after = \"part name\" }",
        ));
    }
    let free = matches!(p.burn, Some(RawBurn::Free));
    let atmospheric = p.atmospheric.ok_or_else(|| {
        issue(
            join(path, "atmospheric"),
            "a part with propellant needs atmospheric = true (burns in [0, tau_1]) or false",
        )
    })?;
    Ok(Part {
        name: p.name.clone(),
        dry_kg: dry,
        propellant_kg: prop,
        thrust_n: thrust,
        mass_flow_kg_s: flow,
        back_pressure: bp,
        ignite,
        drop: drop.unwrap_or(When::Burnout),
        drop_default: drop.is_none(),
        free,
        atmospheric,
    })
}

/// Engines burning together add their DeltaT(h) tables (Eq. 3.5); they must share the
/// altitude grid.
fn add_back_pressure(
    path: &str,
    sum: Option<BackPressure>,
    altitude_m: &[f64],
    delta_n: &[f64],
) -> Checked<BackPressure> {
    match sum {
        None => Ok(BackPressure {
            altitude_m: altitude_m.to_vec(),
            delta_thrust_n: delta_n.to_vec(),
        }),
        Some(mut s) if s.altitude_m == altitude_m => {
            for (a, b) in s.delta_thrust_n.iter_mut().zip(delta_n) {
                *a += b;
            }
            Ok(s)
        }
        Some(_) => Err(issue(
            join(path, "altitude_m"),
            "engines that burn together must give back_pressure on the same altitude_m points",
        )),
    }
}

/// Ignition and burnout times (s, full throttle) of the burning parts.
struct Timeline {
    ignition_s: Vec<f64>,
    burnout_s: Vec<f64>,
}

impl Timeline {
    fn lay(parts: &[Part]) -> Checked<Self> {
        let n = parts.len();
        let mut ign: Vec<Option<f64>> = vec![None; n];
        for _ in 0..=n {
            for (k, p) in parts.iter().enumerate() {
                if !p.burns() || ign[k].is_some() {
                    continue;
                }
                ign[k] = match p.ignite {
                    When::Liftoff => Some(0.0),
                    When::Time(t) => Some(t),
                    When::After(j) => ign[j].map(|t| t + parts[j].burn_s()),
                    _ => None,
                };
            }
        }
        for (k, p) in parts.iter().enumerate() {
            if let When::After(j) = p.ignite {
                if !parts[j].burns() {
                    return Err(issue(
                        format!("parts[{k}].ignite.after"),
                        format!(
                            "part \"{}\" has no propellant, so no burnout",
                            parts[j].name
                        ),
                    ));
                }
            }
            if p.burns() && ign[k].is_none() {
                return Err(issue(
                    format!("parts[{k}].ignite"),
                    "the ignitions wait for each other in a circle",
                ));
            }
        }
        let ignition_s: Vec<f64> = ign.iter().map(|t| t.unwrap_or(f64::NAN)).collect();
        let burnout_s = parts
            .iter()
            .zip(&ignition_s)
            .map(|(p, t)| if p.burns() { t + p.burn_s() } else { f64::NAN })
            .collect();
        Ok(Self {
            ignition_s,
            burnout_s,
        })
    }

    fn drop_s(&self, parts: &[Part], k: usize) -> Option<f64> {
        let end = self
            .burnout_s
            .iter()
            .copied()
            .filter(|t| !t.is_nan())
            .fold(0.0, f64::max);
        if parts[k].drop_default && (self.burnout_s[k] - end).abs() <= SAME_TIME_S {
            return None;
        }
        match parts[k].drop {
            When::Burnout => Some(self.burnout_s[k]),
            When::After(j) => Some(self.burnout_s[j]),
            When::Time(t) => Some(t),
            // A condition drop is placed by the planner (`Vehicle::with_drops_at`).
            When::Liftoff | When::Never | When::Condition(_) => None,
        }
    }

    fn segments(&self, parts: &[Part]) -> Checked<Vec<ThrustSegment>> {
        let mut times: Vec<f64> = Vec::new();
        for k in 0..parts.len() {
            if parts[k].burns() {
                times.push(self.ignition_s[k]);
                times.push(self.burnout_s[k]);
            }
            times.extend(self.drop_s(parts, k));
        }
        times.sort_by(f64::total_cmp);
        times.dedup_by(|b, a| *b - *a <= SAME_TIME_S);
        if times.first().is_none_or(|&t| t > SAME_TIME_S) {
            return Err(issue("parts", "no part ignites at lift-off"));
        }
        let end = *times.last().expect("times");
        let same = |a: f64, b: f64| (a - b).abs() <= SAME_TIME_S;
        for k in 0..parts.len() {
            if let Some(t) = self.drop_s(parts, k) {
                let path = format!("parts[{k}].drop");
                if same(t, 0.0) || t > end + SAME_TIME_S {
                    return Err(issue(
                        path,
                        format!("the drop at {t} s is not inside the powered flight (0, {end}] s"),
                    ));
                }
                if parts[k].burns() && t < self.burnout_s[k] - SAME_TIME_S {
                    return Err(issue(
                        path,
                        format!(
                            "part \"{}\" would drop at {t} s, before its burnout at {} s",
                            parts[k].name, self.burnout_s[k]
                        ),
                    ));
                }
            }
        }
        let mut segments: Vec<ThrustSegment> = Vec::new();
        for w in times.windows(2) {
            let (a, b) = (w[0], w[1]);
            let burning: Vec<usize> = (0..parts.len())
                .filter(|&k| {
                    parts[k].burns()
                        && self.ignition_s[k] <= a + SAME_TIME_S
                        && self.burnout_s[k] >= b - SAME_TIME_S
                })
                .collect();
            if burning.is_empty() {
                return Err(issue(
                    "parts",
                    format!(
                        "no part burns between {a} s and {b} s: a vehicle burns without a gap (the optimal coast of the vacuum phase is the solver's)"
                    ),
                ));
            }
            let free: Vec<usize> = burning.iter().copied().filter(|&k| parts[k].free).collect();
            let last = same(b, end);
            if let Some(&k) = free.first() {
                if !last || burning.len() > 1 || !same(a, self.ignition_s[k]) {
                    return Err(issue(
                        format!("parts[{k}].burn"),
                        "burn = \"free\" belongs to the part that burns alone at the end",
                    ));
                }
            }
            let name = burning
                .iter()
                .map(|&k| parts[k].name.as_str())
                .collect::<Vec<_>>()
                .join("+");
            let thrust: f64 = burning.iter().map(|&k| parts[k].thrust_n).sum();
            let flow: f64 = burning.iter().map(|&k| parts[k].mass_flow_kg_s).sum();
            let mut bp = None;
            for &k in &burning {
                if let Some(b) = &parts[k].back_pressure {
                    bp = Some(add_back_pressure(
                        &format!("parts[{k}].engines"),
                        bp,
                        &b.altitude_m,
                        &b.delta_thrust_n,
                    )?);
                }
            }
            let jettison: f64 = (0..parts.len())
                .filter(|&k| self.drop_s(parts, k).is_some_and(|t| same(t, b)))
                .map(|k| parts[k].dry_kg)
                .sum::<f64>()
                + 0.0;
            let propellant: f64 = burning
                .iter()
                .map(|&k| parts[k].mass_flow_kg_s * (b - a))
                .sum();
            let free_seg = !free.is_empty();
            segments.push(ThrustSegment {
                name: if segments.iter().any(|s| s.name == name) {
                    format!("{name}#{}", segments.len() + 1)
                } else {
                    name
                },
                vacuum_thrust_n: thrust,
                mass_flow_kg_s: flow,
                propellant_kg: if free_seg {
                    parts[free[0]].propellant_kg
                } else {
                    propellant
                },
                jettison_kg: jettison,
                burn: if free_seg {
                    BurnLength::Free
                } else {
                    BurnLength::Depletion
                },
                atmospheric: burning.iter().any(|&k| parts[k].atmospheric),
                back_pressure: bp,
                continues_previous: false,
            });
        }
        Ok(segments)
    }
}

impl Part {
    /// Full-throttle burn time (s).
    fn burn_s(&self) -> f64 {
        self.propellant_kg / self.mass_flow_kg_s
    }
}
