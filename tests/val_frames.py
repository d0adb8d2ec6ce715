#!/usr/bin/env python3
"""Dev check of src/frames/earth_orientation.rs against ERFA (pyerfa, the library under
astropy): writes tests/data/frames_erfa.csv, which tests/frames_erfa.rs reads.

For each epoch and Earth-fixed state (ITRF with no polar motion, m and m/s) the CSV holds
- the EME2000 state by ERFA's IAU 1976/1980 chain (pmat76, nut80 with all 106 terms,
  obl80, gmst82, eqeq94): what the crate implements, with the series truncated;
- the GCRS state by ERFA's IAU 2006/2000A chain (c2t06a, x_p = y_p = 0): the modern frame,
  which the crate's GCRF (the FK5 chain plus the frame bias) approximates.
Velocities: v_I = M (v_F + omega x r_F) with the model's omega_E = 7.2921159e-5 rad/s.

Run: python3 tests/val_frames.py  (needs: pip install pyerfa numpy, or astropy)
"""
import csv
import os
import sys

import warnings

import erfa
import numpy as np

OMEGA = 7.2921159e-5
EPOCHS = [
    ("1995-03-21T00:00:00Z", 0.4),
    ("2000-01-01T12:00:00Z", 0.355),
    ("2004-04-06T07:51:28.386009Z", -0.4399619),
    ("2010-07-15T18:30:00Z", -0.1),
    ("2016-12-31T06:00:00Z", 0.6),
    ("2020-02-29T23:59:00Z", -0.2),
    ("2026-06-01T12:00:00Z", 0.0),
    ("2026-06-01T12:14:42.5Z", 0.05),
    ("2031-11-11T03:33:33Z", -0.5),
    ("2040-01-01T00:00:00Z", 0.2),
    ("2049-12-31T12:00:00Z", -0.8),
]
STATES = [
    ((5.61e6, -9.2e5, 3.03e6), (10.0, 20.0, 5.0)),
    ((-1033479.3830, 7901295.2754, 6380356.5958), (-3225.636520, -2872.451450, 5531.924446)),
    ((6.6e6, 0.0, 0.0), (0.0, 7.0e3, 1.0e3)),
    ((0.0, 0.0, 6.5e6), (7.5e3, 0.0, 0.0)),
]


def parse(iso):
    d, t = iso.rstrip("Z").split("T")
    y, mo, dd = (int(x) for x in d.split("-"))
    h, mi, s = t.split(":")
    return erfa.dtf2d("UTC", y, mo, dd, int(h), int(mi), float(s))


def main():
    warnings.simplefilter("ignore")  # ERFA flags years past its leap-second table as dubious
    rows = []
    for iso, dut1 in EPOCHS:
        u1, u2 = parse(iso)
        t1, t2 = erfa.taitt(*erfa.utctai(u1, u2))
        ut1a, ut1b = erfa.utcut1(u1, u2, dut1)
        p = erfa.pmat76(t1, t2)
        dpsi, deps = erfa.nut80(t1, t2)
        n = erfa.numat(erfa.obl80(t1, t2), dpsi, deps)
        gst = erfa.gmst82(ut1a, ut1b) + erfa.eqeq94(t1, t2)
        m_fk5 = erfa.rz(gst, n @ p)  # J2000 -> PEF
        m_06 = erfa.c2t06a(t1, t2, ut1a, ut1b, 0.0, 0.0)  # GCRS -> ITRS
        for r, v in STATES:
            r = np.array(r)
            v = np.array(v)
            vi = v + np.cross([0.0, 0.0, OMEGA], r)
            row = [iso, dut1, *r, *v]
            row += [*(m_fk5.T @ r), *(m_fk5.T @ vi)]
            row += [*(m_06.T @ r), *(m_06.T @ vi)]
            rows.append(row)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "frames_erfa.csv")
    cols = ["epoch_utc", "ut1_minus_utc_s"]
    cols += [f"ecef_{k}" for k in ("x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps")]
    cols += [f"eme2000_{k}" for k in ("x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps")]
    cols += [f"gcrs06_{k}" for k in ("x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps")]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in rows:
            w.writerow([row[0]] + [repr(float(x)) for x in row[1:]])
    print(f"wrote {path}: {len(rows)} rows (erfa {erfa.__version__})")


if __name__ == "__main__":
    sys.exit(main())
