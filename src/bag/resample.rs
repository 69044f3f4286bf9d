//! Resampling messages onto the sample period (docs/deployment.md §1).
//!
//! Sample times are the multiples of the period P on the bag's clock (nanoseconds since the
//! epoch), so two imports of one bag, or of two topics, share one grid. The sample at time T
//! summarises the window (T − P, T] of each topic, by its stamp (header or log time):
//!
//! * `mean`: the mean of the window's messages (the default: uses every message, averages out
//!   jitter and noise; a signal that changes within the window is seen at about T − P/2),
//! * `last`: the value of the window's latest message (what a controller reading the topic at T
//!   would have; at most one message period old).
//!
//! Rows cover the windows strictly between every topic's first and last message window (those
//! two may be covered only in part). A window in which some topic has no message cannot be
//! formed: nothing is filled in, the row is left out (a gap, reported with its topic and times;
//! the rows around it are then more than half a period apart, which `estimate` reports by the
//! same rule, `data::timing`) or, with `OnGap::Error`, the import stops. A message whose stamp
//! equals the latest one of its topic so far is a repeat and is left out; one stamped before it
//! is a step back and is placed by its stamp; both are counted (or, with `OnGap::Error`, stop
//! the import).

use serde::{Deserialize, Serialize};

use super::reader::ns_text;
use crate::data::timing::{secs, OnGap, Step, TimeLog};

/// How a window becomes a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Resample {
    /// Mean of the window's messages (default).
    #[default]
    Mean,
    /// The window's latest message.
    Last,
}

impl Resample {
    pub fn name(self) -> &'static str {
        match self {
            Resample::Mean => "mean",
            Resample::Last => "last",
        }
    }
}

/// The window holding a stamp: w with (w − 1)·P < s ≤ w·P.
pub fn window_of(stamp_ns: i64, period_ns: i64) -> i64 {
    (stamp_ns - 1).div_euclid(period_ns) + 1
}

/// One topic's windows: counts, sums, the latest value and the stamp range of each.
struct Source {
    topic: String,
    width: usize,
    base: i64,
    n: Vec<u32>,
    sum: Vec<f64>,
    last: Vec<f64>,
    last_stamp: Vec<i64>,
    first_stamp: Vec<i64>,
    max_stamp: Option<i64>,
    min_stamp: Option<i64>,
    messages: u64,
}

impl Source {
    fn slot(&mut self, w: i64) -> usize {
        if self.n.is_empty() {
            self.base = w;
        }
        if w < self.base {
            let k = (self.base - w) as usize;
            let width = self.width;
            let front = |v: &mut Vec<f64>, per: usize| {
                v.splice(0..0, std::iter::repeat_n(0.0, k * per));
            };
            front(&mut self.sum, width);
            front(&mut self.last, width);
            self.n.splice(0..0, std::iter::repeat_n(0, k));
            self.last_stamp.splice(0..0, std::iter::repeat_n(i64::MIN, k));
            self.first_stamp.splice(0..0, std::iter::repeat_n(i64::MAX, k));
            self.base = w;
        }
        let i = (w - self.base) as usize;
        if i >= self.n.len() {
            let len = i + 1;
            self.n.resize(len, 0);
            self.sum.resize(len * self.width, 0.0);
            self.last.resize(len * self.width, 0.0);
            self.last_stamp.resize(len, i64::MIN);
            self.first_stamp.resize(len, i64::MAX);
        }
        i
    }

    fn count(&self, w: i64) -> u32 {
        if w < self.base {
            return 0;
        }
        self.n.get((w - self.base) as usize).copied().unwrap_or(0)
    }
}

/// A topic's messages per window over the rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PerWindow {
    pub min: u32,
    pub median: u32,
    pub max: u32,
}

/// The resampled rows.
#[derive(Debug, Clone)]
pub struct Resampled {
    /// Window numbers of the rows (sample time = window · P ns).
    pub windows: Vec<i64>,
    /// Per row, every source's values in source order.
    pub values: Vec<Vec<f64>>,
    /// Per row, messages per source.
    pub counts: Vec<Vec<u32>>,
    /// Per source: messages used, and per window over the rows.
    pub messages: Vec<u64>,
    pub per_window: Vec<PerWindow>,
    /// Sources that had no message at all.
    pub empty: Vec<bool>,
}

/// Windows for several topics at once.
pub struct Resampler {
    period_ns: i64,
    method: Resample,
    on_gap: OnGap,
    sources: Vec<Source>,
    /// Irregularities found (counts and the first descriptions).
    pub log: TimeLog,
}

impl Resampler {
    /// `sources`: (topic, values per message).
    pub fn new(period_ns: i64, method: Resample, on_gap: OnGap, sources: &[(String, usize)]) -> Resampler {
        let sources = sources
            .iter()
            .map(|(topic, width)| Source {
                topic: topic.clone(),
                width: *width,
                base: 0,
                n: vec![],
                sum: vec![],
                last: vec![],
                last_stamp: vec![],
                first_stamp: vec![],
                max_stamp: None,
                min_stamp: None,
                messages: 0,
            })
            .collect();
        Resampler { period_ns, method, on_gap, sources, log: TimeLog::default() }
    }

    /// Add one message of source `s` (its `width` values, already in dataset units). `Ok(Some)`
    /// is a warning to show now; `Err` a sentence to stop on (`OnGap::Error`).
    pub fn push(&mut self, s: usize, stamp_ns: i64, values: &[f64]) -> std::result::Result<Option<String>, String> {
        let src = &mut self.sources[s];
        let mut warning = None;
        if let Some(max) = src.max_stamp {
            if stamp_ns <= max {
                let (step, text) = if stamp_ns == max {
                    (
                        Step::Repeat { dt_s: 0.0 },
                        format!("repeat: topic {}: a second message stamped {}; it is left out", src.topic, ns_text(stamp_ns as u64)),
                    )
                } else {
                    let back = (max - stamp_ns) as f64 * 1e-9;
                    (
                        Step::StepBack { back_s: back },
                        format!(
                            "step back: topic {}: a message stamped {} comes after one stamped {} ({} s later); it is placed by its stamp",
                            src.topic,
                            ns_text(stamp_ns as u64),
                            ns_text(max as u64),
                            secs(back)
                        ),
                    )
                };
                if self.on_gap == OnGap::Error {
                    return Err(text);
                }
                let repeat = matches!(step, Step::Repeat { .. });
                if self.log.add(&step, || text.clone()) {
                    warning = Some(text);
                }
                if repeat {
                    return Ok(warning);
                }
            }
        }
        src.max_stamp = Some(src.max_stamp.map_or(stamp_ns, |m| m.max(stamp_ns)));
        src.min_stamp = Some(src.min_stamp.map_or(stamp_ns, |m| m.min(stamp_ns)));
        src.messages += 1;
        let w = window_of(stamp_ns, self.period_ns);
        let i = src.slot(w);
        let k = src.width;
        src.n[i] += 1;
        for (a, v) in src.sum[i * k..(i + 1) * k].iter_mut().zip(values) {
            *a += v;
        }
        if stamp_ns > src.last_stamp[i] {
            src.last_stamp[i] = stamp_ns;
            src.last[i * k..(i + 1) * k].copy_from_slice(&values[..k]);
        }
        src.first_stamp[i] = src.first_stamp[i].min(stamp_ns);
        Ok(warning)
    }

    /// Messages pushed per source so far.
    pub fn messages(&self, s: usize) -> u64 {
        self.sources[s].messages
    }

    /// Form the rows over the sources `used` (others are ignored, e.g. absent optional GRFs);
    /// `warn` receives the warnings to show now.
    pub fn finish(mut self, used: &[bool], warn: &mut dyn FnMut(&str)) -> std::result::Result<(Resampled, TimeLog), String> {
        let p = self.period_ns;
        let ids: Vec<usize> = (0..self.sources.len()).filter(|s| used[*s]).collect();
        let empty: Vec<bool> = self.sources.iter().map(|s| s.messages == 0).collect();
        if let Some(&s) = ids.iter().find(|s| empty[**s]) {
            return Err(format!("topic {} has no usable message", self.sources[s].topic));
        }
        let range = |s: &Source| (window_of(s.min_stamp.unwrap_or(0), p), window_of(s.max_stamp.unwrap_or(0), p));
        let start = ids.iter().map(|s| range(&self.sources[*s]).0).max().unwrap_or(0) + 1;
        let end = ids.iter().map(|s| range(&self.sources[*s]).1).min().unwrap_or(0) - 1;
        if start > end {
            let spans: Vec<String> = ids
                .iter()
                .map(|s| {
                    let src = &self.sources[*s];
                    format!("{} from {} to {}", src.topic, ns_text(src.min_stamp.unwrap_or(0) as u64), ns_text(src.max_stamp.unwrap_or(0) as u64))
                })
                .collect();
            return Err(format!(
                "the topics share no full sample window of {} s (a row needs every topic in the windows strictly between each one's first and last message): {}",
                secs(p as f64 * 1e-9),
                spans.join("; ")
            ));
        }
        // Gaps: runs of windows in which some topic has no message (one gap per run of rows
        // that cannot be formed, however many topics are missing in it).
        let formable = |w: i64| ids.iter().all(|s| self.sources[*s].count(w) > 0);
        let mut w = start;
        while w <= end {
            if formable(w) {
                w += 1;
                continue;
            }
            let a = w;
            while w <= end && !formable(w) {
                w += 1;
            }
            let b = w - 1;
            let missing = (b - a + 1) as u64;
            let mut holes = Vec::new();
            let mut dt_max = 0.0f64;
            for &s in &ids {
                let src = &self.sources[s];
                if (a..=b).all(|x| src.count(x) > 0) {
                    continue;
                }
                let first_empty = (a..=b).find(|x| src.count(*x) == 0).unwrap_or(a);
                let before = (src.base..first_empty).rev().find(|x| src.count(*x) > 0);
                let after = (first_empty..src.base + src.n.len() as i64).find(|x| src.count(*x) > 0);
                let t0 = before.map_or(first_empty * p - p, |x| src.last_stamp[(x - src.base) as usize]);
                let t1 = after.map_or(b * p, |x| src.first_stamp[(x - src.base) as usize]);
                let dt = (t1 - t0) as f64 * 1e-9;
                dt_max = dt_max.max(dt);
                holes.push(format!("topic {} has no message between {} and {} ({} s apart)", src.topic, ns_text(t0 as u64), ns_text(t1 as u64), secs(dt)));
            }
            let text = format!(
                "gap: {}: the {missing} sample{} from bag time {} to {} (t_s {} … {} s) cannot be formed and {} left out",
                holes.join("; "),
                if missing == 1 { "" } else { "s" },
                ns_text((a * p) as u64),
                ns_text((b * p) as u64),
                secs((a - start) as f64 * p as f64 * 1e-9),
                secs((b - start) as f64 * p as f64 * 1e-9),
                if missing == 1 { "is" } else { "are" }
            );
            if self.on_gap == OnGap::Error {
                return Err(text);
            }
            if self.log.add(&Step::Gap { dt_s: dt_max, missing }, || text.clone()) {
                warn(&text);
            }
        }
        let mut out = Resampled {
            windows: vec![],
            values: vec![],
            counts: vec![],
            messages: self.sources.iter().map(|s| s.messages).collect(),
            per_window: vec![],
            empty,
        };
        for w in start..=end {
            if ids.iter().any(|s| self.sources[*s].count(w) == 0) {
                continue;
            }
            let mut row = Vec::new();
            let mut counts = Vec::new();
            for &s in &ids {
                let src = &self.sources[s];
                let i = (w - src.base) as usize;
                let k = src.width;
                let n = src.n[i];
                counts.push(n);
                match self.method {
                    Resample::Mean => row.extend(src.sum[i * k..(i + 1) * k].iter().map(|v| v / n as f64)),
                    Resample::Last => row.extend_from_slice(&src.last[i * k..(i + 1) * k]),
                }
            }
            out.windows.push(w);
            out.values.push(row);
            out.counts.push(counts);
        }
        for j in 0..ids.len() {
            let mut c: Vec<u32> = out.counts.iter().map(|r| r[j]).collect();
            c.sort_unstable();
            out.per_window.push(match (c.first(), c.last()) {
                (Some(&min), Some(&max)) => PerWindow { min, median: c[c.len() / 2], max },
                _ => PerWindow { min: 0, median: 0, max: 0 },
            });
        }
        self.log.first.truncate(TimeLog::KEEP);
        Ok((out, std::mem::take(&mut self.log)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: i64 = 50_000_000;

    #[test]
    fn windows_are_closed_at_the_sample_time() {
        assert_eq!(window_of(P, P), 1);
        assert_eq!(window_of(P + 1, P), 2);
        assert_eq!(window_of(1, P), 1);
        assert_eq!(window_of(0, P), 0);
        assert_eq!(window_of(-1, P), 0);
    }

    #[test]
    fn mean_last_gaps_repeats_and_step_backs() {
        let mut r = Resampler::new(P, Resample::Mean, OnGap::Warn, &[("/a".into(), 1)]);
        // 10 ms messages over 0 … 1 s, value = the stamp in ms; a hole from 400 to 560 ms
        for ms in (0..=1000).step_by(10).filter(|ms| !(410..=550).contains(ms)) {
            assert!(r.push(0, ms * 1_000_000, &[ms as f64]).unwrap().is_none());
        }
        assert!(r.push(0, 1_000_000_000, &[0.0]).unwrap().unwrap().starts_with("repeat: topic /a"));
        assert!(r.push(0, 990_000_000, &[990.0]).unwrap().unwrap().contains("step back: topic /a"));
        let mut warned = vec![];
        let (out, log) = r.finish(&[true], &mut |w| warned.push(w.to_string())).unwrap();
        // windows 1 … 19 (0 and 20 are the first and last), less 9, 10, 11 (410 … 550 ms empty)
        assert_eq!(out.windows.first(), Some(&1));
        assert_eq!(out.windows.last(), Some(&19));
        assert_eq!(out.windows.len(), 19 - 3);
        assert_eq!(out.values[0], vec![30.0]); // mean of 10 … 50
        assert_eq!((log.gaps, log.missing, log.repeats, log.step_backs), (1, 3, 1, 1));
        assert!(warned[0].contains("topic /a has no message between 0.400000000 s and 0.560000000 s (0.16 s apart): the 3 samples"), "{}", warned[0]);
        let mut r = Resampler::new(P, Resample::Last, OnGap::Error, &[("/a".into(), 1)]);
        r.push(0, 5, &[1.0]).unwrap();
        assert!(r.push(0, 5, &[1.0]).unwrap_err().starts_with("repeat"));
    }
}
