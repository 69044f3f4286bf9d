//! Mean and spread over seeds.

/// Mean and population standard deviation; (NaN, NaN) for no values (there is no spread to report).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (m, (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt())
}

#[cfg(test)]
mod tests {
    #[test]
    fn mean_sd_of_a_known_sample() {
        let (m, s) = super::mean_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!((m, s), (5.0, 2.0));
        let (m, s) = super::mean_sd(&[]);
        assert!(m.is_nan() && s.is_nan(), "no values: NaN, not a number that looks measured");
    }
}
