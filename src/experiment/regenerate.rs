//! `reproduce --regenerate-datasets`: rerun the simulator for every dataset of a config, with
//! the exact configuration recorded in each dataset's JSON sidecar (robot and gait parameters,
//! terrain, conditions, samples, seed, sampling), and overwrite the CSV and sidecar atomically.
//! A dataset without a sidecar, or whose sidecar was not written by `resbench simulate`, is an
//! error naming the file: the tool cannot know how it was made.

use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};
use serde::de::DeserializeOwned;

use crate::config::Config;
use crate::data::csv::{sidecar_path, write_dataset};
use crate::error::{Error, Result};
use crate::sim::{generate, SimConfig};

fn field<T: DeserializeOwned>(meta: &serde_json::Value, key: &str, file: &Path) -> Result<T> {
    let v = meta.get(key).ok_or_else(|| Error::data(file, format!("the sidecar has no `{key}`; it was not written by `resbench simulate`")))?;
    serde_json::from_value(v.clone()).map_err(|e| {
        Error::data(file, format!("sidecar field `{key}` does not fit this version's simulator ({e}); regenerate with `resbench simulate`"))
    })
}

/// The simulator configuration recorded in a dataset's sidecar.
pub fn recorded_config(csv: &Path) -> Result<SimConfig> {
    let side = sidecar_path(csv);
    let text = std::fs::read_to_string(&side).map_err(|e| Error::io(&side, e))?;
    let meta: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::data(&side, format!("the sidecar is not valid JSON: {e}")))?;
    if meta.get("generator").and_then(|g| g.as_str()) != Some("resbench simulate") {
        return Err(Error::data(&side, "not made by `resbench simulate`, so it cannot be regenerated"));
    }
    let cfg = SimConfig {
        params: field(&meta, "params", &side)?,
        conditions: field(&meta, "conditions", &side)?,
        terrain: field(&meta, "terrain", &side)?,
        samples: field(&meta, "samples", &side)?,
        seed: field(&meta, "seed", &side)?,
        sampling: field(&meta, "sampling", &side)?,
    };
    cfg.validate()?;
    Ok(cfg)
}

/// Regenerate every dataset of `config`: the tables' datasets, the held-out test sets and the
/// frontier's datasets, each file once (a progress bar per dataset).
pub fn regenerate_datasets(config: &Config) -> Result<()> {
    // check every sidecar first, so nothing is overwritten when one of them is unusable
    let mut seen = std::collections::HashSet::new();
    let frontier = config.frontier.iter().flat_map(|f| f.datasets.iter());
    let plans: Vec<_> = config
        .datasets
        .iter()
        .chain(&config.held_out)
        .chain(frontier)
        .filter(|d| seen.insert(d.path.clone()))
        .map(|d| recorded_config(&d.path).map(|c| (d, c)))
        .collect::<Result<_>>()?;
    for (d, cfg) in plans {
        let bar = ProgressBar::new(cfg.samples as u64);
        bar.set_style(
            ProgressStyle::with_template("{msg:>10} {bar:40} {pos}/{len} samples (eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_message(d.name.clone());
        let ds = generate(&cfg, |k| bar.set_position(k as u64))?;
        bar.finish_and_clear();
        write_dataset(&ds, &d.path)?;
        println!("regenerated {} ({} samples) → {}", d.name, ds.len(), d.path.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dataset_not_made_by_the_simulator_cannot_be_regenerated() {
        let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/synthetic.csv");
        let e = recorded_config(&fixture).unwrap_err().to_string();
        assert!(e.contains("synthetic.json") && e.contains("resbench simulate"), "{e}");
    }

    #[test]
    fn the_committed_flat_dataset_records_a_usable_config() {
        let flat = Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/lilibot_flat.csv");
        let cfg = recorded_config(&flat).unwrap();
        assert_eq!(cfg.samples, 5000);
        assert_eq!(cfg.terrain.degrees(), 0.0);
    }
}
