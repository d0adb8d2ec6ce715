//! Which runs a shard flies: shard K of N (0 <= K < N) flies every run i with
//! i mod N = K. `--shard auto` reads K and N from the job-array variables of a batch
//! scheduler (docs/campaigns.md).

use crate::error::{Error, InputError};
use serde::{Deserialize, Serialize};

/// Shard K of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    pub fn owns(&self, run: u64) -> bool {
        run % self.count == self.index
    }
}

/// The variable that gives N where the scheduler does not (Kubernetes indexed Jobs, AWS
/// Batch array jobs): the number of shards.
pub const SHARD_COUNT_VAR: &str = "ASCENT_SHARD_COUNT";

fn bad(message: String) -> Error {
    Error::Input(InputError::new("--shard", "", message))
}

/// Parse `K/N` (0 <= K < N).
pub fn parse(text: &str) -> Result<Shard, Error> {
    let (k, n) = text
        .split_once('/')
        .ok_or_else(|| bad(format!("expected K/N (e.g. 0/4) or auto, got {text:?}")))?;
    let num = |s: &str| {
        s.trim()
            .parse::<u64>()
            .map_err(|_| bad(format!("expected K/N with whole numbers, got {text:?}")))
    };
    let (index, count) = (num(k)?, num(n)?);
    if count == 0 || index >= count {
        return Err(bad(format!("expected 0 <= K < N in K/N, got {text:?}")));
    }
    Ok(Shard { index, count })
}

/// K and N from the environment (`lookup` is `std::env::var` outside tests): Slurm job
/// arrays (`SLURM_ARRAY_TASK_ID` with `SLURM_ARRAY_TASK_MIN` and `SLURM_ARRAY_TASK_COUNT`,
/// or `_MAX`; K = ID - MIN), Kubernetes indexed Jobs (`JOB_COMPLETION_INDEX`) and AWS Batch
/// array jobs (`AWS_BATCH_JOB_ARRAY_INDEX`), the last two with N from
/// [`SHARD_COUNT_VAR`]. An array with gaps (`--array=0,2,5`) has no shard layout: use
/// `--shard K/N`.
pub fn from_env(lookup: &dyn Fn(&str) -> Option<String>) -> Result<Shard, Error> {
    let num = |var: &str| -> Result<Option<u64>, Error> {
        match lookup(var) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<u64>()
                .map(Some)
                .map_err(|_| bad(format!("{var}={v:?} is not a whole number >= 0"))),
        }
    };
    let checked = |index: u64, count: u64, from: &str| {
        if count == 0 || index >= count {
            Err(bad(format!(
                "{from}: shard {index} of {count} is not a valid shard (0 <= K < N)"
            )))
        } else {
            Ok(Shard { index, count })
        }
    };
    if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
        let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let count = match (num("SLURM_ARRAY_TASK_COUNT")?, num("SLURM_ARRAY_TASK_MAX")?) {
            (Some(c), max) => {
                if let Some(max) = max {
                    if max + 1 - min != c {
                        return Err(bad(format!(
                            "the Slurm array {min}-{max} has gaps ({c} tasks); use --shard K/N"
                        )));
                    }
                }
                c
            }
            (None, Some(max)) => max + 1 - min,
            (None, None) => {
                return Err(bad(
                    "SLURM_ARRAY_TASK_ID without SLURM_ARRAY_TASK_COUNT or _MAX".into(),
                ))
            }
        };
        return checked(id.saturating_sub(min), count, "Slurm");
    }
    for var in ["JOB_COMPLETION_INDEX", "AWS_BATCH_JOB_ARRAY_INDEX"] {
        if let Some(index) = num(var)? {
            let count = num(SHARD_COUNT_VAR)?.ok_or_else(|| {
                bad(format!(
                    "{var} is set but {SHARD_COUNT_VAR} (the number of shards) is not"
                ))
            })?;
            return checked(index, count, var);
        }
    }
    Err(bad(
        "--shard auto: none of SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX is set".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn k_of_n_parses_and_partitions() {
        let s = parse("1/4").unwrap();
        assert_eq!(s, Shard { index: 1, count: 4 });
        assert_eq!(
            (0..12).filter(|&i| s.owns(i)).collect::<Vec<_>>(),
            vec![1, 5, 9]
        );
        for bad in ["4/4", "1/0", "x/2", "3", "-1/2"] {
            assert!(matches!(parse(bad), Err(Error::Input(_))), "{bad}");
        }
    }

    #[test]
    fn schedulers_give_the_shard() {
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "8"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(from_env(&slurm).unwrap(), Shard { index: 2, count: 4 });
        let slurm_max = env(&[("SLURM_ARRAY_TASK_ID", "0"), ("SLURM_ARRAY_TASK_MAX", "3")]);
        assert_eq!(from_env(&slurm_max).unwrap(), Shard { index: 0, count: 4 });
        let gaps = env(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_MAX", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert!(from_env(&gaps).is_err());
        let k8s = env(&[("JOB_COMPLETION_INDEX", "3"), (SHARD_COUNT_VAR, "8")]);
        assert_eq!(from_env(&k8s).unwrap(), Shard { index: 3, count: 8 });
        let aws = env(&[("AWS_BATCH_JOB_ARRAY_INDEX", "0"), (SHARD_COUNT_VAR, "2")]);
        assert_eq!(from_env(&aws).unwrap(), Shard { index: 0, count: 2 });
        assert!(from_env(&env(&[("JOB_COMPLETION_INDEX", "3")])).is_err());
        assert!(from_env(&env(&[])).is_err());
        assert!(from_env(&env(&[
            ("JOB_COMPLETION_INDEX", "9"),
            (SHARD_COUNT_VAR, "8")
        ]))
        .is_err());
    }
}
