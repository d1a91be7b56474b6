//! curve.svg: the four panels of the paper's Fig. 5 (cost per step, steps to failure,
//! θ, critic output) against episodes, averaged over blocks of episodes.

use cpg_biped_core::learner::{EpisodeRecord, IterationRecord};
use plotters::prelude::*;
use std::path::Path;

/// Block means of `f` over the records: (episode at block end, mean).
fn blocks(
    records: &[EpisodeRecord],
    block: usize,
    f: impl Fn(&EpisodeRecord) -> f64,
) -> Vec<(f64, f64)> {
    records
        .chunks(block)
        .map(|c| {
            let mean = c.iter().map(&f).sum::<f64>() / c.len() as f64;
            (c.last().unwrap().episode as f64, mean)
        })
        .filter(|(_, v)| v.is_finite())
        .collect()
}

fn range(series: &[&[(f64, f64)]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(_, v) in s.iter() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

pub fn plot_curve(path: &Path, records: &[EpisodeRecord]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let tmp = path.with_extension("svg.tmp");
    {
        let root = SVGBackend::new(&tmp, (1000, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        if records.is_empty() {
            root.present().map_err(|e| err(&e))?;
        } else {
            let block = (records.len() / 200).max(1);
            let x_max = records.last().unwrap().episode as f64;
            let x_min = records[0].episode as f64 - 1.0;
            let cost = blocks(records, block, |r| r.mean_cost);
            let steps = blocks(records, block, |r| r.steps as f64);
            let critic = blocks(records, block, |r| r.mean_critic);
            let thetas: Vec<Vec<(f64, f64)>> = (0..9)
                .map(|i| blocks(records, block, |r| r.theta.0[i]))
                .collect();
            let panels = root.split_evenly((4, 1));
            let titles = [
                "(a) average cost per step",
                "(b) steps until failure",
                "(c) actor parameter θ",
                "(d) mean critic output",
            ];
            for (k, area) in panels.iter().enumerate() {
                let series: Vec<&[(f64, f64)]> = match k {
                    0 => vec![&cost],
                    1 => vec![&steps],
                    2 => thetas.iter().map(|t| t.as_slice()).collect(),
                    _ => vec![&critic],
                };
                let (lo, hi) = range(&series);
                let mut chart = ChartBuilder::on(area)
                    .caption(titles[k], ("sans-serif", 16))
                    .margin(8)
                    .x_label_area_size(24)
                    .y_label_area_size(60)
                    .build_cartesian_2d(x_min..x_max, lo..hi)
                    .map_err(|e| err(&e))?;
                chart
                    .configure_mesh()
                    .x_desc("episode")
                    .x_label_formatter(&|x| format!("{x:.0}"))
                    .draw()
                    .map_err(|e| err(&e))?;
                for (i, s) in series.iter().enumerate() {
                    let color = Palette99::pick(i).to_rgba();
                    let line = chart
                        .draw_series(LineSeries::new(s.iter().copied(), color.stroke_width(2)))
                        .map_err(|e| err(&e))?;
                    if k == 2 {
                        line.label(format!("θ{}", i + 1)).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                        });
                    }
                }
                if k == 2 {
                    chart
                        .configure_series_labels()
                        .position(SeriesLabelPosition::UpperRight)
                        .background_style(WHITE.mix(0.8))
                        .draw()
                        .map_err(|e| err(&e))?;
                }
            }
            root.present().map_err(|e| err(&e))?;
        }
    }
    std::fs::rename(&tmp, path).map_err(|e| err(&e))
}

/// A series of points with its legend.
type NamedSeries<'a> = (String, &'a [(f64, f64)]);

/// curve.svg of a batch learner: (a) the best and the mean walking time of each batch and
/// (b) the recommended θ1..θ8, against episodes.
pub fn plot_iterations(path: &Path, records: &[IterationRecord]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let tmp = path.with_extension("svg.tmp");
    {
        let root = SVGBackend::new(&tmp, (1000, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        if !records.is_empty() {
            let x_max = records.last().unwrap().episode as f64;
            let point = |f: &dyn Fn(&IterationRecord) -> f64| -> Vec<(f64, f64)> {
                records.iter().map(|r| (r.episode as f64, f(r))).collect()
            };
            let best = point(&|r| r.best_walk_s);
            let mean = point(&|r| r.mean_walk_s);
            let thetas: Vec<Vec<(f64, f64)>> = (0..8).map(|i| point(&|r| r.theta.0[i])).collect();
            let panels = root.split_evenly((2, 1));
            let walks: Vec<(&str, &[(f64, f64)])> = vec![("best", &best), ("mean", &mean)];
            let theta_series: Vec<(String, &[(f64, f64)])> = thetas
                .iter()
                .enumerate()
                .map(|(i, t)| (format!("θ{}", i + 1), t.as_slice()))
                .collect();
            let named: [(&str, Vec<NamedSeries>); 2] = [
                (
                    "(a) walking time of each batch, s",
                    walks.iter().map(|(n, s)| (n.to_string(), *s)).collect(),
                ),
                ("(b) recommended θ", theta_series),
            ];
            for (area, (title, series)) in panels.iter().zip(named) {
                let slices: Vec<&[(f64, f64)]> = series.iter().map(|(_, s)| *s).collect();
                let (lo, hi) = range(&slices);
                let mut chart = ChartBuilder::on(area)
                    .caption(title, ("sans-serif", 16))
                    .margin(8)
                    .x_label_area_size(24)
                    .y_label_area_size(60)
                    .build_cartesian_2d(0.0..x_max, lo..hi)
                    .map_err(|e| err(&e))?;
                chart
                    .configure_mesh()
                    .x_desc("episode")
                    .x_label_formatter(&|x| format!("{x:.0}"))
                    .draw()
                    .map_err(|e| err(&e))?;
                for (i, (name, s)) in series.iter().enumerate() {
                    let color = Palette99::pick(i).to_rgba();
                    chart
                        .draw_series(LineSeries::new(s.iter().copied(), color.stroke_width(2)))
                        .map_err(|e| err(&e))?
                        .label(name.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperLeft)
                    .background_style(WHITE.mix(0.8))
                    .draw()
                    .map_err(|e| err(&e))?;
            }
        }
        root.present().map_err(|e| err(&e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| err(&e))
}
