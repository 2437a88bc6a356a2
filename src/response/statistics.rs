//! The statistics over random-track samples that a statistics table holds for each peak
//! column (`<peak>_<statistic>`) and a bound may name: each one entry of [`STATISTICS`],
//! its name, its words and how it is taken from a sample.
//!
//! `std` is the sample standard deviation (n - 1); `p50` and `p95` interpolate linearly
//! between order statistics (Hyndman & Fan type 7, as numpy and R default);
//! `p95_upper95` is a one-sided 95 % upper confidence bound of the 95th percentile from
//! the order statistics, the smallest `x_(r)` with `P(Binomial(n, 0.95) < r) >= 0.95`
//! (S. S. Wilks, "Determination of sample sizes for setting tolerance limits", Ann. Math.
//! Statist. 12 (1941) 91-96): with 59 samples the sample maximum, empty below 59.

/// The finite values of one column over the rows of a group, sorted, with their mean.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    sorted: Vec<f64>,
    mean: f64,
}

impl Sample {
    /// Of the finite values of `x`; `None` if there are none.
    pub fn of(x: &[f64]) -> Option<Self> {
        let mut sorted: Vec<f64> = x.iter().copied().filter(|v| v.is_finite()).collect();
        if sorted.is_empty() {
            return None;
        }
        sorted.sort_by(f64::total_cmp);
        let mean = sorted.iter().sum::<f64>() / sorted.len() as f64;
        Some(Self { sorted, mean })
    }

    pub fn len(&self) -> usize {
        self.sorted.len()
    }

    pub fn is_empty(&self) -> bool {
        self.sorted.is_empty()
    }

    /// Type-7 quantile: the sorted values interpolated at `h = (n - 1) p`.
    pub fn quantile(&self, p: f64) -> f64 {
        let v = &self.sorted;
        let h = (v.len() - 1) as f64 * p;
        let (lo, frac) = (h.floor() as usize, h - h.floor());
        if lo + 1 < v.len() { v[lo] + frac * (v[lo + 1] - v[lo]) } else { v[lo] }
    }

    /// Sample standard deviation (n - 1); 0 for one value.
    pub fn std(&self) -> f64 {
        let (v, n, mean) = (&self.sorted, self.sorted.len(), self.mean);
        if n > 1 { (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt() } else { 0.0 }
    }
}

/// A statistic over the random-track samples of a row of the statistics table.
#[derive(Clone, Copy)]
pub struct Statistic {
    /// Its name: in a bound's `statistic`, and as a column's suffix (`<peak>_<name>`).
    pub name: &'static str,
    pub words: &'static str,
    /// Its value of a sample; `None` where the sample cannot give it.
    pub value: fn(&Sample) -> Option<f64>,
    /// The fewest samples that give it a value, and why: a bound on it in a study with
    /// fewer could never be checked.
    pub min_samples: (usize, &'static str),
}

/// A statistic that one sample gives.
const ANY: (usize, &str) = (1, "");

/// Every statistic, in the statistics table's order.
pub const STATISTICS: &[Statistic] = &[
    Statistic { name: "mean", words: "Mean", value: |s| Some(s.mean), min_samples: ANY },
    Statistic { name: "std", words: "Standard deviation", value: |s| Some(s.std()), min_samples: ANY },
    Statistic { name: "min", words: "Smallest value", value: |s| s.sorted.first().copied(), min_samples: ANY },
    Statistic { name: "max", words: "Largest value", value: |s| s.sorted.last().copied(), min_samples: ANY },
    Statistic { name: "p50", words: "Median", value: |s| Some(s.quantile(0.5)), min_samples: ANY },
    Statistic { name: "p95", words: "95th percentile", value: |s| Some(s.quantile(0.95)), min_samples: ANY },
    Statistic {
        name: "p95_upper95",
        words: "One-sided 95 % upper confidence bound of the 95th percentile",
        value: |s| upper_bound_rank(s.len(), 0.95, 0.95).map(|r| s.sorted[r - 1]),
        min_samples: (59, "1 - 0.95^n >= 0.95 first holds at n = 59 (Wilks)"),
    },
];

impl Statistic {
    pub fn parse(name: &str) -> Option<&'static Statistic> {
        STATISTICS.iter().find(|s| s.name == name)
    }

    /// The statistic of that name, which the code names.
    ///
    /// # Panics
    /// If there is none (a test calls it with every name the code uses).
    pub fn named(name: &str) -> &'static Statistic {
        Self::parse(name).unwrap_or_else(|| panic!("no statistic `{name}`"))
    }

    /// The statistics' names, for a message.
    pub fn names() -> Vec<&'static str> {
        STATISTICS.iter().map(|s| s.name).collect()
    }
}

impl std::fmt::Debug for Statistic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

impl PartialEq for Statistic {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

/// The smallest rank r (1-based) with `P(Binomial(n, p) <= r - 1) >= confidence`: the
/// order statistic `x_(r)` bounds the p-quantile from above with that confidence.
pub fn upper_bound_rank(n: usize, p: f64, confidence: f64) -> Option<usize> {
    let mut cdf = 0.0;
    let mut pmf = (1.0 - p).powi(n as i32); // P(B = 0)
    for r in 1..=n {
        cdf += pmf; // P(B <= r - 1)
        if cdf >= confidence - 1e-12 {
            return Some(r);
        }
        let i = (r - 1) as f64;
        pmf *= (n as f64 - i) / (i + 1.0) * p / (1.0 - p);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(name: &str, s: &Sample) -> Option<f64> {
        (Statistic::named(name).value)(s)
    }

    /// By hand: 1..=5 has mean 3, sample std √2.5 = 1.5811, p50 3, p95 at h = 3.8:
    /// 4 + 0.8 x 1 = 4.8; five samples are too few for the 95/95 bound.
    #[test]
    fn statistics_by_hand() {
        let s = Sample::of(&[3.0, 1.0, 5.0, f64::NAN, 2.0, 4.0]).unwrap();
        assert_eq!(s.len(), 5);
        for (name, want) in [("mean", 3.0), ("min", 1.0), ("max", 5.0), ("p50", 3.0)] {
            assert_eq!(value(name, &s), Some(want), "{name}");
        }
        assert!((value("std", &s).unwrap() - 2.5f64.sqrt()).abs() < 1e-15);
        assert!((value("p95", &s).unwrap() - 4.8).abs() < 1e-12);
        assert_eq!(value("p95_upper95", &s), None);
        assert_eq!(Sample::of(&[f64::NAN]), None);
    }

    /// Wilks: with 59 samples the maximum bounds the 95th percentile at 95 % (1 -
    /// 0.95^59 = 0.9515 >= 0.95, while 58 give 0.9489); with 93 the second largest
    /// (P(B <= 91) = 1 - 0.95^93 - 93 x 0.05 x 0.95^92 = 0.9520).
    #[test]
    fn wilks_ranks() {
        assert_eq!(upper_bound_rank(58, 0.95, 0.95), None);
        assert_eq!(upper_bound_rank(59, 0.95, 0.95), Some(59));
        assert_eq!(upper_bound_rank(93, 0.95, 0.95), Some(92));
        assert_eq!(upper_bound_rank(92, 0.95, 0.95), Some(92));
        let x: Vec<f64> = (1..=59).map(f64::from).collect();
        assert_eq!(value("p95_upper95", &Sample::of(&x).unwrap()), Some(59.0));
    }

    /// Each statistic's fewest samples are the fewest that give it a value.
    #[test]
    fn the_fewest_samples_give_a_value() {
        for st in STATISTICS {
            let n = st.min_samples.0;
            let x: Vec<f64> = (1..=n).map(|k| k as f64).collect();
            assert!((st.value)(&Sample::of(&x).unwrap()).is_some(), "{} of {n}", st.name);
            if n > 1 {
                assert_eq!((st.value)(&Sample::of(&x[1..]).unwrap()), None, "{} of {}", st.name, n - 1);
            }
        }
    }

    /// Every name the code asks for exists, and each name is one statistic's.
    #[test]
    fn the_named_statistics_exist() {
        for name in ["mean", "p95", "p95_upper95"] {
            assert_eq!(Statistic::named(name).name, name);
        }
        let names: std::collections::HashSet<_> = Statistic::names().into_iter().collect();
        assert_eq!(names.len(), STATISTICS.len());
    }
}
