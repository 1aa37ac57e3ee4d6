//! Feature statistics as LeRobot keeps them (`meta/stats.json` for the dataset, the
//! `stats/<feature>/<stat>` columns of the episode metadata for each episode): min, max,
//! mean, std, count and the quantiles q01, q10, q50, q90, q99, per value of a vector
//! feature (shape `[d]`) and per channel of an image (shape `[3, 1, 1]`, pixels in 0–1).
//! LeRobot normalises a policy's inputs and outputs with them. The quantiles here are
//! exact (linear interpolation between the sorted values, numpy's default) where
//! LeRobot's writer estimates them from histograms.

use serde_json::{Map, Value, json};

/// LeRobot's quantiles (`DEFAULT_QUANTILES`) and their keys.
pub const QUANTILES: [(&str, f64); 5] = [
    ("q01", 0.01),
    ("q10", 0.10),
    ("q50", 0.50),
    ("q90", 0.90),
    ("q99", 0.99),
];

/// One feature's statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct Stats {
    /// Shape of each statistic: `[d]` for a vector, `[3, 1, 1]` for an image.
    pub shape: Vec<usize>,
    /// Each statistic but the count, by key (`min`, `max`, `mean`, `std`, `q01`, …), one
    /// value per element of `shape`.
    pub values: Vec<(&'static str, Vec<f64>)>,
    /// Number of frames.
    pub count: u64,
}

/// The `q` quantile of `n` sorted values, `sorted(i)` the i-th, interpolated linearly.
fn quantile(n: usize, q: f64, sorted: impl Fn(usize) -> f64) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let pos = q * (n - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    let frac = pos - lo as f64;
    sorted(lo) + (sorted(hi) - sorted(lo)) * frac
}

fn assemble(shape: Vec<usize>, count: u64, cols: Vec<Summary>) -> Stats {
    let pick = |f: fn(&Summary) -> f64| cols.iter().map(f).collect::<Vec<f64>>();
    let mut values = vec![
        ("min", pick(|s| s.min)),
        ("max", pick(|s| s.max)),
        ("mean", pick(|s| s.mean)),
        ("std", pick(|s| s.std)),
    ];
    for (i, (key, _)) in QUANTILES.iter().enumerate() {
        values.push((*key, cols.iter().map(|s| s.quantiles[i]).collect()));
    }
    Stats {
        shape,
        values,
        count,
    }
}

struct Summary {
    min: f64,
    max: f64,
    mean: f64,
    std: f64,
    quantiles: [f64; 5],
}

/// Statistics of a vector feature of `dims` values per frame, `values` frame after frame.
pub fn of_vectors(values: &[f64], dims: usize) -> Stats {
    let frames = values.len().checked_div(dims).unwrap_or(0);
    let cols = (0..dims)
        .map(|d| {
            let mut col: Vec<f64> = values.iter().skip(d).step_by(dims).copied().collect();
            col.sort_by(f64::total_cmp);
            let n = col.len().max(1) as f64;
            let mean = col.iter().sum::<f64>() / n;
            let var = col.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
            Summary {
                min: col.first().copied().unwrap_or(0.0),
                max: col.last().copied().unwrap_or(0.0),
                mean,
                std: var.sqrt(),
                quantiles: QUANTILES.map(|(_, q)| quantile(col.len(), q, |i| col[i])),
            }
        })
        .collect();
    assemble(vec![dims], frames as u64, cols)
}

/// Statistics of a binary RGB image feature: per channel, `set[c]` of `pixels` pixels are
/// 1 (the others 0), over `frames` frames.
pub fn of_binary_image(set: [u64; 3], pixels: u64, frames: u64) -> Stats {
    let cols = set
        .iter()
        .map(|&s| {
            let clear = pixels - s;
            let p = if pixels == 0 {
                0.0
            } else {
                s as f64 / pixels as f64
            };
            let sorted = |i: usize| if (i as u64) < clear { 0.0 } else { 1.0 };
            Summary {
                min: if clear > 0 { 0.0 } else { 1.0 },
                max: if s > 0 { 1.0 } else { 0.0 },
                mean: p,
                std: (p * (1.0 - p)).max(0.0).sqrt(),
                quantiles: QUANTILES.map(|(_, q)| quantile(pixels as usize, q, sorted)),
            }
        })
        .collect();
    assemble(vec![3, 1, 1], frames, cols)
}

/// `values` (flat, row-major) nested to `shape` as JSON arrays.
fn shaped(values: &[f64], shape: &[usize]) -> Value {
    match shape {
        [] | [_] => json!(values),
        [first, rest @ ..] => {
            let inner = values.len() / (*first).max(1);
            Value::Array(
                values
                    .chunks(inner.max(1))
                    .map(|c| shaped(c, rest))
                    .collect(),
            )
        }
    }
}

impl Stats {
    /// As `meta/stats.json` has a feature's statistics.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        for (key, v) in &self.values {
            m.insert((*key).to_string(), shaped(v, &self.shape));
        }
        m.insert("count".into(), json!([self.count]));
        Value::Object(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_are_per_value_and_quantiles_interpolate_as_numpy_does() {
        // Two values per frame, five frames.
        let v = [1.0, 10.0, 2.0, 20.0, 3.0, 30.0, 4.0, 40.0, 5.0, 50.0];
        let s = of_vectors(&v, 2);
        let get = |k: &str| s.values.iter().find(|(n, _)| *n == k).unwrap().1.clone();
        assert_eq!(s.count, 5);
        assert_eq!(get("min"), vec![1.0, 10.0]);
        assert_eq!(get("max"), vec![5.0, 50.0]);
        assert_eq!(get("mean"), vec![3.0, 30.0]);
        assert!((get("std")[0] - 2f64.sqrt()).abs() < 1e-12);
        // numpy.quantile([1, 2, 3, 4, 5], 0.1) = 1.4
        assert!((get("q10")[0] - 1.4).abs() < 1e-12);
        assert_eq!(get("q50"), vec![3.0, 30.0]);
        let j = s.to_json();
        assert_eq!(j["count"], json!([5]));
        assert_eq!(j["max"], json!([5.0, 50.0]));
    }

    #[test]
    fn a_binary_image_has_its_statistics_per_channel_shaped_3_1_1() {
        // Red set in a quarter of 100 pixels, green nowhere, blue nowhere.
        let s = of_binary_image([25, 0, 0], 100, 4);
        let j = s.to_json();
        assert_eq!(j["mean"], json!([[[0.25]], [[0.0]], [[0.0]]]));
        assert_eq!(j["max"], json!([[[1.0]], [[0.0]], [[0.0]]]));
        assert_eq!(j["q99"][0], json!([[1.0]]));
        assert_eq!(j["q50"][0], json!([[0.0]]));
        assert!((j["std"][0][0][0].as_f64().unwrap() - 0.1875f64.sqrt()).abs() < 1e-12);
        assert_eq!(j["count"], json!([4]));
    }
}
