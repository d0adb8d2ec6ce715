#!/usr/bin/env python3
"""Independent check of an OEM written by `ascent export`: parse it with the `oem` package
(a CCSDS OEM reader we did not write) and compare every state with profile.csv after the
documented rotation, computed here with numpy and ERFA (pyerfa):
  ECEF    = R3(omega_E t) ECI, v_F = R3(omega_E t)(v - omega x r)   (exact; tolerance: the
            message's rounding, 1 mm and 1 micrometre/s)
  EME2000 = ERFA's IAU 1976/1980 chain (106-term nutation) of the ECEF state (2 mas)
  GCRF    = ERFA's IAU 2006/2000A c2t06a of the ECEF state, x_p = y_p = 0 (70 mas: the
            IAU 1976/1980 model's celestial pole offsets, docs/output-format.md)
Also: one segment per continuous arc (a segment per change of profile phase), each
starting where the one before stops, and every profile row present.

Usage: val_oem.py OEM DIR FRAME   (DIR holds summary.json and profile.csv)
Exit 0 when it agrees, 1 when not; prints the worst differences.
"""
import csv
import json
import sys
import warnings

import erfa
import numpy as np
from oem import OrbitEphemerisMessage

MAS = np.pi / 180 / 3600 / 1000


def rot3(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def main(oem_path, run_dir, frame):
    warnings.simplefilter("ignore")
    summary = json.load(open(f"{run_dir}/summary.json"))
    fr = summary["frame"]
    omega = fr["earth_rotation_rad_s"]
    dut1 = fr["ut1_minus_utc_s"] or 0.0
    rows = list(csv.DictReader(open(f"{run_dir}/profile.csv")))
    ephem = OrbitEphemerisMessage.open(oem_path)
    from astropy.time import Time

    t0 = Time(fr["epoch_utc"].rstrip("Z"), scale="utc", format="isot")
    segs = list(ephem.segments)
    phases = [rows[0]["phase"]] + [b["phase"] for a, b in zip(rows, rows[1:]) if a["phase"] != b["phase"]]
    ok = True
    if len(segs) != len(phases):
        print(f"FAIL: {len(segs)} segments for {len(phases)} arcs ({phases})")
        ok = False
    for a, b in zip(segs, segs[1:]):
        if abs((b.useable_start_time - a.useable_stop_time).sec) > 1e-6:
            print(f"FAIL: a segment stops at {a.useable_stop_time}, the next starts at {b.useable_start_time}")
            ok = False
    want_ref = {"ECEF": "ITRF2000", "EME2000": "EME2000", "GCRF": "GCRF"}[frame]
    by_t = {}
    for seg in segs:
        if seg.metadata["REF_FRAME"] != want_ref or seg.metadata["CENTER_NAME"] != "EARTH":
            print(f"FAIL: REF_FRAME {seg.metadata['REF_FRAME']}, CENTER_NAME {seg.metadata['CENTER_NAME']}")
            ok = False
        for st in seg.states:
            t = (st.epoch - t0).sec
            by_t.setdefault(round(t, 6), []).append((st.position * 1e3, st.velocity * 1e3))
    worst_r = worst_v = 0.0
    tol_ang = {"ECEF": 0.0, "EME2000": 2.0 * MAS, "GCRF": 70.0 * MAS}[frame]
    ok_r = ok_v = True
    missing = 0
    for row in rows:
        t = float(row["t_s"])
        r = np.array([float(row[k]) for k in ("x_m", "y_m", "z_m")])
        v = np.array([float(row[k]) for k in ("vx_mps", "vy_mps", "vz_mps")])
        m = rot3(omega * t)
        w = np.array([0.0, 0.0, omega])
        rf, vf = m @ r, m @ (v - np.cross(w, r))
        if frame == "ECEF":
            re, ve = rf, vf
        else:
            from astropy import units as u

            tt = t0 + t * u.s  # SI seconds from lift-off
            utc1, utc2 = tt.utc.jd1, tt.utc.jd2
            t1, t2 = tt.tt.jd1, tt.tt.jd2
            ut1a, ut1b = erfa.utcut1(utc1, utc2, dut1)
            if frame == "GCRF":
                mat = erfa.c2t06a(t1, t2, ut1a, ut1b, 0.0, 0.0)
            else:
                p = erfa.pmat76(t1, t2)
                dpsi, deps = erfa.nut80(t1, t2)
                n = erfa.numat(erfa.obl80(t1, t2), dpsi, deps)
                mat = erfa.rz(erfa.gmst82(ut1a, ut1b) + erfa.eqeq94(t1, t2), n @ p)
            re, ve = mat.T @ rf, mat.T @ (vf + np.cross(w, rf))
        got = by_t.get(round(t, 6))
        if not got:
            missing += 1
            continue
        for gr, gv in got:
            dr, dv = np.linalg.norm(gr - re), np.linalg.norm(gv - ve)
            worst_r, worst_v = max(worst_r, dr), max(worst_v, dv)
            if dr > tol_ang * np.linalg.norm(re) + 1e-3:
                ok_r = False
            if dv > tol_ang * np.linalg.norm(ve) + 2e-6:
                ok_v = False
    n_states = sum(len(x) for x in by_t.values())
    print(
        f"{oem_path}: {len(segs)} segments, {n_states} states, {len(rows)} profile rows; "
        f"{frame}: worst |dr| {worst_r:.4g} m, |dv| {worst_v:.4g} m/s"
    )
    if missing:
        print(f"FAIL: {missing} profile rows have no state in the OEM")
        ok = False
    if not (ok_r and ok_v):
        print(f"FAIL: a state is beyond the tolerance ({tol_ang / MAS:g} mas + rounding)")
        ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
