//! The lift-off epoch: the UTC instant of t = 0 (mission key `epoch_utc`), with UT1 - UTC,
//! and the time scales the Earth-orientation rotations need (TT, UT1), by `hifitime`
//! (its leap-second table). A flight across a leap second is labelled 1 s late after it:
//! hifitime 4.3 counts 1 s, not 2 s, from 23:59:59 to 00:00:00 across the 2016 leap
//! second (none has been announced since).

use super::earth_orientation::{TimeArgs, DAYS_PER_JULIAN_CENTURY};
use hifitime::{Duration, Epoch, TimeScale};

/// MJD of J2000.0 (2000-01-01 12:00) in any time scale.
const MJD_J2000: f64 = 51544.5;

/// Largest |UT1 - UTC| accepted (s): the IERS keeps it below 0.9 s.
pub const MAX_UT1_MINUS_UTC_S: f64 = 0.9;

/// The instant of lift-off (t = 0 of every trajectory) on the civil and astronomical clocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftoffEpoch {
    pub utc: Epoch,
    /// UT1 - UTC (s), as the IERS Bulletin A gives it for the day.
    pub ut1_minus_utc_s: f64,
}

impl LiftoffEpoch {
    /// Parse an ISO 8601 UTC date and time `YYYY-MM-DDThh:mm:ss[.fff...]Z` (the `Z`
    /// required: the instant is in UTC). The error says what is expected.
    pub fn parse(text: &str, ut1_minus_utc_s: f64) -> Result<Self, String> {
        let expected = "expected a UTC date and time in ISO 8601, YYYY-MM-DDThh:mm:ss[.fff]Z \
                        (e.g. \"2026-06-01T12:00:00Z\")";
        let s = text.trim();
        let body = s
            .strip_suffix('Z')
            .ok_or_else(|| format!("{expected}, got {text:?}"))?;
        let b = body.as_bytes();
        let digits = |r: std::ops::Range<usize>| r.clone().all(|i| b[i].is_ascii_digit());
        let shape = b.len() >= 19
            && digits(0..4)
            && b[4] == b'-'
            && digits(5..7)
            && b[7] == b'-'
            && digits(8..10)
            && b[10] == b'T'
            && digits(11..13)
            && b[13] == b':'
            && digits(14..16)
            && b[16] == b':'
            && digits(17..19)
            && (b.len() == 19 || (b[19] == b'.' && b.len() > 20 && digits(20..b.len())));
        if !shape {
            return Err(format!("{expected}, got {text:?}"));
        }
        let num = |r: std::ops::Range<usize>| body[r].parse::<u32>().unwrap_or(0);
        let (year, month, day) = (num(0..4) as i32, num(5..7) as u8, num(8..10) as u8);
        let (hour, minute, second) = (num(11..13) as u8, num(14..16) as u8, num(17..19) as u8);
        if !(1972..=2200).contains(&year) {
            return Err(format!(
                "expected a year in [1972, 2200] (UTC with leap seconds), got {text:?}"
            ));
        }
        let nanos = if b.len() > 20 {
            let frac = &body[20..];
            let padded: String = frac.chars().chain("000000000".chars()).take(9).collect();
            padded.parse::<u32>().unwrap_or(0)
        } else {
            0
        };
        let utc = Epoch::maybe_from_gregorian(
            year,
            month,
            day,
            hour,
            minute,
            second,
            nanos,
            TimeScale::UTC,
        )
        .map_err(|_| format!("{text:?} is not a valid date and time ({expected})"))?;
        if !(ut1_minus_utc_s.is_finite() && ut1_minus_utc_s.abs() <= MAX_UT1_MINUS_UTC_S) {
            return Err(format!(
                "expected UT1 - UTC in [-{MAX_UT1_MINUS_UTC_S}, {MAX_UT1_MINUS_UTC_S}] s, got {ut1_minus_utc_s}"
            ));
        }
        Ok(Self {
            utc,
            ut1_minus_utc_s,
        })
    }

    /// The instant `t_s` SI seconds after lift-off.
    pub fn at(&self, t_s: f64) -> Epoch {
        self.utc + Duration::from_seconds(t_s)
    }

    /// The time arguments of [`super::earth_orientation`] at `t_s` after lift-off.
    pub fn time_args(&self, t_s: f64) -> TimeArgs {
        let e = self.at(t_s);
        TimeArgs {
            tt_centuries: (e.to_mjd_tt_days() - MJD_J2000) / DAYS_PER_JULIAN_CENTURY,
            ut1_days: e.to_mjd_utc_days() - MJD_J2000 + self.ut1_minus_utc_s / 86400.0,
        }
    }

    /// The epoch as the mission file writes it (`2026-06-01T12:00:00Z`, fraction if any).
    pub fn iso_utc(&self) -> String {
        let mut s = ccsds_utc(self.utc);
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
        s.push('Z');
        s
    }
}

impl serde::Serialize for LiftoffEpoch {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = ser.serialize_struct("LiftoffEpoch", 2)?;
        st.serialize_field("epoch_utc", &self.iso_utc())?;
        st.serialize_field("ut1_minus_utc_s", &self.ut1_minus_utc_s)?;
        st.end()
    }
}

/// A CCSDS time tag in UTC: `YYYY-MM-DDThh:mm:ss.fffffffff` (nanoseconds).
pub fn ccsds_utc(e: Epoch) -> String {
    let (y, mo, d, h, mi, s, ns) = e.to_gregorian(TimeScale::UTC);
    format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ns:09}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_iso_utc_and_rejects_the_rest() {
        let e = LiftoffEpoch::parse("2026-06-01T12:00:00Z", 0.0).unwrap();
        assert_eq!(e.iso_utc(), "2026-06-01T12:00:00Z");
        assert_eq!(ccsds_utc(e.at(1.5)), "2026-06-01T12:00:01.500000000");
        let f = LiftoffEpoch::parse("2026-06-01T12:00:00.25Z", -0.1).unwrap();
        assert_eq!(f.iso_utc(), "2026-06-01T12:00:00.25Z");
        for bad in [
            "2026-06-01T12:00:00",
            "2026-06-01 12:00:00Z",
            "2026-13-01T12:00:00Z",
            "2026-02-30T12:00:00Z",
            "2026-06-01T25:00:00Z",
            "1960-06-01T12:00:00Z",
            "2026-06-01T12:00:00.Z",
            "tomorrow",
        ] {
            assert!(LiftoffEpoch::parse(bad, 0.0).is_err(), "{bad}");
        }
        assert!(LiftoffEpoch::parse("2026-06-01T12:00:00Z", 1.2).is_err());
    }

    #[test]
    fn time_scales() {
        // J2000.0 is 2000-01-01 11:58:55.816 UTC (TT - UTC = 32.184 + 32 s).
        let e = LiftoffEpoch::parse("2000-01-01T11:58:55.816Z", 0.0).unwrap();
        let a = e.time_args(0.0);
        assert!(a.tt_centuries.abs() * 36525.0 * 86400.0 < 1e-6, "{a:?}");
        // UT1 then is UTC: 64.184 s before J2000.0 on the UT1 scale.
        assert!((a.ut1_days * 86400.0 + 64.184).abs() < 1e-5, "{a:?}");
        // 2026: TT - UTC = 32.184 s + 37 leap seconds.
        let e = LiftoffEpoch::parse("2026-06-01T12:00:00Z", 0.3).unwrap();
        let a = e.time_args(0.0);
        let utc_days = e.utc.to_mjd_utc_days() - MJD_J2000;
        assert!((a.tt_centuries * 36525.0 - utc_days) * 86400.0 - 69.184 < 1e-5);
        assert!(((a.ut1_days - utc_days) * 86400.0 - 0.3).abs() < 1e-5);
    }
}
