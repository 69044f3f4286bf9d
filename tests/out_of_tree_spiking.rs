//! A spiking model defined outside the crate (`lif`, `tests/common`) and added with
//! `Kinds::add_spec` goes everywhere a built-in spiking model goes, because the harness and the
//! report learn what they need from the model itself: it is searched on the frontier and listed as
//! the best spiking configuration, it records the spike trace of Figs. 6–7 as the figure model,
//! and it has its row in the efficiency table. No kind name is involved anywhere.

mod common;

use std::path::{Path, PathBuf};

use resbench::experiment::Harness;
use resbench::report;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const CONFIG: &str = r#"
[protocol]
seeds = 2
selection_seeds = 1
ridges = [1e-4, 1e-2]

[[datasets]]
name = "flat"
path = "FIXTURE"

[[models]]
name = "spiky"
kind = "lif"
params = { neurons = 12 }

[[models]]
name = "identity"
kind = "identity"

[scenarios]
window = { leg = "FR", start = 20, end = 80 }

[figures]
model = "spiky"

[frontier]
models = ["spiky"]
budgets = [6, 16]
trials = 4
rungs = 2
eta = 2
test_seeds = 2
paper = { name = "spiky_paper", kind = "lif", params = { neurons = 12 } }
baseline = { name = "identity", kind = "identity" }
[[frontier.datasets]]
name = "flat"
path = "FIXTURE"
"#;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn an_out_of_tree_spiking_model_reaches_the_frontier_the_spike_figures_and_the_efficiency_table() {
    let out = std::env::temp_dir().join(format!("resbench-lif-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let fixture = root().join("tests/fixtures/synthetic.csv");
    let text = CONFIG.replace("FIXTURE", &fixture.display().to_string());
    let h = Harness::from_text(&text, Path::new("lif.toml"), &out, common::kinds()).unwrap();
    let s = h.reproduce().unwrap();
    assert!(s.frontier.search.ran > 0 && s.frontier.test.ran > 0, "the frontier searched `lif`");
    report::write_all_with(&out, h.kinds()).unwrap();

    // frontier: both budgets won by a `lif` search, listed as the best spiking configuration
    let fr = read(&out.join("frontier.csv"));
    for b in [6, 16] {
        assert!(fr.lines().any(|l| l.starts_with(&format!("flat,search,spiky,lif,{b},"))), "{fr}");
    }
    assert!(fr.lines().any(|l| l.starts_with("flat,paper,spiky_paper,lif,12,")), "the paper point counts its liquid neurons: {fr}");
    let md = read(&out.join("REPORT.md"));
    let best = md.split("Best spiking configuration per budget").nth(1).expect("the best-spiking table");
    let rows: Vec<&str> = best.lines().filter(|l| l.starts_with("| 6 |") || l.starts_with("| 16 |")).collect();
    assert_eq!(rows.len(), 2, "{best}");
    for (r, b) in rows.iter().zip([6, 16]) {
        assert!(r.contains(&format!("neurons={b}")) && r.contains("gain=") && r.contains("leak="), "{r}");
    }
    assert!(md.contains("the best spiking configuration has") && md.contains("LIF: neurons = budget"), "{md}");

    // Figs. 6–7 from the figure model's own spike trace
    let spikes = read(&out.join("traces/spikes.csv"));
    assert!(spikes.lines().filter(|l| l.starts_with("E,")).count() > 0, "E spikes recorded");
    assert!(spikes.contains("tau_ms,,20\n") && spikes.contains("window_ms,,50\n"), "the model's own τ and W");
    for f in ["fig6_rates.svg", "fig7_state.svg"] {
        assert!(!read(&out.join(f)).contains("no spike trace"), "{f} is a placeholder");
    }

    // efficiency: the spiking model's row with its spike counts
    let eff = read(&out.join("efficiency.csv"));
    let row = eff.lines().find(|l| l.starts_with("spiky,lif,")).unwrap_or_else(|| panic!("{eff}"));
    let cols: Vec<&str> = row.split(',').collect();
    assert_eq!(cols[4], "12", "neurons: {row}");
    assert!(cols[8].parse::<f64>().unwrap() > 0.0, "synaptic events per sample: {row}");
    if std::env::var_os("RESBENCH_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&out);
    }
}
