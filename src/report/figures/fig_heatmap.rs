//! `fig_heatmap.svg`: every model (rows, in config order) on every Table I dataset (columns):
//! clean test MSE over the dataset's best model's (from [`crate::report::rankings`]), log colour
//! scale, the ratio printed in each cell (a bold frame: the dataset's best; an italic value:
//! not separated from the best, docs/protocol.md §15). A colour bar on the right carries the
//! ratio's ticks.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::Result;
use crate::report::plot::{log_ticks, placeholder, svg, tick_label, DESC_SIZE, FONT, LABEL_SIZE};
use crate::report::rankings::Ranking;

/// The file name.
pub const FILE: &str = "fig_heatmap.svg";

/// Viridis at five stops (its published end and quartile colours), interpolated linearly.
const STOPS: [(f64, (f64, f64, f64)); 5] =
    [(0.0, (253., 231., 37.)), (0.25, (94., 201., 98.)), (0.5, (33., 145., 140.)), (0.75, (59., 82., 139.)), (1.0, (68., 1., 84.))];

/// The colour of `u` in [0, 1] (0 = best, yellow; 1 = worst, dark violet).
pub fn colour(u: f64) -> RGBColor {
    let u = u.clamp(0.0, 1.0);
    let k = STOPS.windows(2).position(|w| u <= w[1].0).unwrap_or(STOPS.len() - 2);
    let ((a, ca), (b, cb)) = (STOPS[k], STOPS[k + 1]);
    let f = if b > a { (u - a) / (b - a) } else { 0.0 };
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    RGBColor(mix(ca.0, cb.0), mix(ca.1, cb.1), mix(ca.2, cb.2))
}

fn ratio_text(r: f64) -> String {
    if r < 9.95 {
        format!("{r:.1}")
    } else {
        format!("{r:.0}")
    }
}

/// Draw the heatmap (a placeholder without rankings).
pub fn draw(rankings: &[Ranking], models: &[String], path: &Path) -> Result<()> {
    if rankings.is_empty() {
        return placeholder(path, "Models × datasets", "no clean test results yet: run `resbench reproduce`");
    }
    let models: Vec<&String> = models.iter().filter(|m| rankings.iter().any(|k| k.rows.iter().any(|r| &r.model == *m))).collect();
    let cell = |d: usize, m: &str| rankings[d].rows.iter().find(|r| r.model == m);
    let worst = rankings.iter().flat_map(|k| k.rows.iter().map(|r| r.ratio)).filter(|r| r.is_finite()).fold(1.0f64, f64::max);
    let top = worst.log10().max(1.0);
    let (nd, nm) = (rankings.len(), models.len());
    let (cw, ch) = (150u32, 34u32);
    let (left, right, up, down) = (190u32, 170u32, 80u32, 20u32);
    let size = (left + cw * nd as u32 + right, up + ch * nm as u32 + down);
    svg(path, size, |root| {
        root.draw(&Text::new(
            "Clean test MSE over each dataset's best model (log colour; italic grey frame: not separated from the best, Welch + Holm, 5 %)",
            (10, 20),
            (FONT, 17),
        ))?;
        for (d, k) in rankings.iter().enumerate() {
            // dataset names over the columns, centred (≈ 0.55 em per character)
            let x = (left + cw * d as u32) as i32 + cw as i32 / 2 - (k.dataset.chars().count() as f64 * 0.55 * LABEL_SIZE as f64 / 2.0) as i32;
            root.draw(&Text::new(k.dataset.clone(), (x, up as i32 - 22), (FONT, LABEL_SIZE)))?;
        }
        for (i, m) in models.iter().enumerate() {
            let y = (up + ch * i as u32) as i32;
            root.draw(&Text::new((*m).clone(), (10, y + ch as i32 / 2 - 7), (FONT, LABEL_SIZE)))?;
            for d in 0..nd {
                let x = (left + cw * d as u32) as i32;
                let rect = [(x, y), (x + cw as i32 - 2, y + ch as i32 - 2)];
                let Some(r) = cell(d, m) else {
                    root.draw(&Rectangle::new(rect, RGBColor(235, 235, 235).filled()))?;
                    root.draw(&Text::new("—", (x + cw as i32 / 2 - 4, y + ch as i32 / 2 - 7), (FONT, LABEL_SIZE)))?;
                    continue;
                };
                let u = r.ratio.max(1.0).log10() / top;
                let c = colour(u);
                root.draw(&Rectangle::new(rect, c.filled()))?;
                let ink = if u > 0.45 { WHITE } else { BLACK };
                let best = r.p_holm.is_none();
                if best {
                    root.draw(&Rectangle::new(rect, BLACK.stroke_width(3)))?;
                } else if !r.separated() {
                    root.draw(&Rectangle::new([(x + 2, y + 2), (x + cw as i32 - 4, y + ch as i32 - 4)], RGBColor(128, 128, 128).stroke_width(2)))?;
                }
                let style = if best || r.separated() { (FONT, LABEL_SIZE + 1).into_font() } else { (FONT, LABEL_SIZE + 1).into_font().style(FontStyle::Italic) };
                let text = format!("{}×", ratio_text(r.ratio));
                root.draw(&Text::new(text, (x + cw as i32 / 2 - 18, y + ch as i32 / 2 - 8), style.color(&ink)))?;
            }
        }
        // colour bar: ratio 1 … 10^top, log ticks
        let bx = (left + cw * nd as u32 + 40) as i32;
        let (by0, by1) = (up as i32, (up + ch * nm as u32) as i32);
        let steps = 100;
        for s in 0..steps {
            let u0 = s as f64 / steps as f64;
            let ya = by1 - ((by1 - by0) as f64 * (s + 1) as f64 / steps as f64) as i32;
            let yb = by1 - ((by1 - by0) as f64 * u0) as i32;
            root.draw(&Rectangle::new([(bx, ya), (bx + 24, yb)], colour(u0 + 0.5 / steps as f64).filled()))?;
        }
        root.draw(&Rectangle::new([(bx, by0), (bx + 24, by1)], BLACK.stroke_width(1)))?;
        for t in log_ticks(1.0, 10f64.powf(top), &[1.0]) {
            let y = by1 - ((by1 - by0) as f64 * t.log10() / top) as i32;
            root.draw(&PathElement::new(vec![(bx + 24, y), (bx + 30, y)], BLACK.stroke_width(1)))?;
            root.draw(&Text::new(format!("{}×", tick_label(&t)), (bx + 33, y - 7), (FONT, LABEL_SIZE)))?;
        }
        root.draw(&Text::new("MSE / best", (bx - 10, by0 - 22), (FONT, DESC_SIZE)))?;
        root.draw(&Text::new("model", (10, by0 - 22), (FONT, DESC_SIZE)))?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_scale_runs_from_viridis_yellow_to_violet() {
        assert_eq!(colour(0.0), RGBColor(253, 231, 37));
        assert_eq!(colour(1.0), RGBColor(68, 1, 84));
        assert_eq!(colour(0.5), RGBColor(33, 145, 140));
        // luminance falls monotonically along the scale (a reader orders the cells by darkness)
        let lum = |c: RGBColor| 0.2126 * c.0 as f64 + 0.7152 * c.1 as f64 + 0.0722 * c.2 as f64;
        let l: Vec<f64> = (0..=20).map(|k| lum(colour(k as f64 / 20.0))).collect();
        assert!(l.windows(2).all(|w| w[1] < w[0]), "{l:?}");
    }
}
