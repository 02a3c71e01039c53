//! Sample statistics of a study's critical speeds.

/// Count, mean, standard deviation (n - 1) and the 5 / 50 / 95 % percentiles of a sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Number of values.
    pub count: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (divisor n - 1; 0 for one value).
    pub sd: f64,
    /// 5 % percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95 % percentile.
    pub p95: f64,
}

/// Statistics of `values`; `None` when empty. Percentiles interpolate linearly between order
/// statistics at rank p (n - 1) (Hyndman & Fan 1996, type 7, the default of R and numpy).
pub fn summarize(values: &[f64]) -> Option<Summary> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let pct = |p: f64| {
        let r = p * (n - 1) as f64;
        let (i, t) = (r.floor() as usize, r - r.floor());
        if i + 1 < n {
            sorted[i] + t * (sorted[i + 1] - sorted[i])
        } else {
            sorted[n - 1]
        }
    };
    Some(Summary {
        count: n,
        mean,
        sd,
        p5: pct(0.05),
        p50: pct(0.5),
        p95: pct(0.95),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_sample() {
        // 1..=101: mean 51, sd sqrt(101*102/12) = 29.3002, p5 = 6, p50 = 51, p95 = 96.
        let v: Vec<f64> = (1..=101).map(f64::from).collect();
        let s = summarize(&v).unwrap();
        assert_eq!(s.count, 101);
        assert!((s.mean - 51.0).abs() < 1e-12);
        assert!((s.sd - (101.0_f64 * 102.0 / 12.0).sqrt()).abs() < 1e-9);
        assert_eq!((s.p5, s.p50, s.p95), (6.0, 51.0, 96.0));
        assert!(summarize(&[]).is_none());
        assert_eq!(summarize(&[3.0]).unwrap().sd, 0.0);
    }
}
