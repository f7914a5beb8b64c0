//! Shards: a deterministic 1/N of a grid, so that N machines can each run one.

use super::grid::argument;
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// A deterministic 1/N of a grid: the runs whose index `i` has `i % count == number - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number K, 1 ≤ K ≤ N.
    pub number: usize,
    /// Number of shards N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// A checked shard K/N.
    pub fn new(number: usize, count: usize) -> Result<Shard> {
        if count == 0 || number == 0 || number > count {
            return Err(argument(
                "shard",
                format!("{number}/{count}"),
                "must be K/N with 1 ≤ K ≤ N",
            ));
        }
        Ok(Shard { number, count })
    }

    /// Parses `K/N` (e.g. `3/8`).
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = || argument("shard", text, "must be K/N with 1 ≤ K ≤ N, e.g. 3/8");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse::<usize>().map_err(|_| bad())?;
        let n = n.trim().parse::<usize>().map_err(|_| bad())?;
        Shard::new(k, n)
    }

    /// Whether run `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.number - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}
