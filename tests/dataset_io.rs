//! Dataset CSV I/O: exact round trip, well-formed variants load to the same numbers, and the
//! synthetic fixture is what its documented command makes.

use std::path::Path;

use resbench::data::{csv, synthetic};

fn fixture(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

#[test]
fn csv_round_trip_is_exact() {
    let ds = synthetic::synthetic_dataset(137, 42);
    let dir = std::env::temp_dir().join(format!("resbench-rt-{}", std::process::id()));
    let path = dir.join("rt.csv");
    csv::write_dataset(&ds, &path).unwrap();
    let back = csv::read_dataset(&path, 1).unwrap();
    assert_eq!(back.t_s, ds.t_s);
    assert_eq!(back.torques, ds.torques);
    assert_eq!(back.grf, ds.grf);
    assert_eq!(back.sidecar, ds.sidecar);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bom_crlf_extra_and_reordered_columns_read_the_same_numbers() {
    let reference = csv::read_dataset(&fixture("tests/fixtures/synthetic.csv"), 1).unwrap().head(60);
    for name in ["bom", "crlf", "extra_columns", "reordered_columns", "spaces_after_commas"] {
        let ds = csv::read_dataset(&fixture(&format!("tests/bad_inputs/good/{name}.csv")), 1).unwrap();
        assert_eq!(ds.t_s, reference.t_s, "{name}");
        assert_eq!(ds.torques, reference.torques, "{name}");
        assert_eq!(ds.grf, reference.grf, "{name}");
    }
}

#[test]
fn a_quoted_crlf_bom_variant_reads_the_same_numbers() {
    // What a spreadsheet may save: a byte-order mark, CRLF line ends and every field quoted
    // (the header's names too), written here by the csv crate from the fixture's records.
    let path = fixture("tests/fixtures/synthetic.csv");
    let reference = csv::read_dataset(&path, 1).unwrap();
    let mut out = ::csv::WriterBuilder::new().quote_style(::csv::QuoteStyle::Always).terminator(::csv::Terminator::CRLF).from_writer(b"\xef\xbb\xbf".to_vec());
    for r in ::csv::ReaderBuilder::new().has_headers(false).from_path(&path).unwrap().records() {
        out.write_record(&r.unwrap()).unwrap();
    }
    let bytes = out.into_inner().unwrap();
    assert!(bytes.starts_with(b"\xef\xbb\xbf\"t_s\",\"") && bytes.windows(5).any(|w| w == b"\"\r\n\"0"));
    let dir = std::env::temp_dir().join(format!("resbench-variant-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let variant = dir.join("quoted_crlf_bom.csv");
    std::fs::write(&variant, bytes).unwrap();
    let ds = csv::read_dataset(&variant, 1).unwrap();
    assert_eq!(ds.t_s, reference.t_s);
    assert_eq!(ds.torques, reference.torques);
    assert_eq!(ds.grf, reference.grf);
    assert_eq!(ds.extra, reference.extra);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn committed_fixture_matches_its_generator_command() {
    // tests/fixtures/synthetic.csv is documented as `resbench synthetic --samples 600 --seed 1`.
    let ds = csv::read_dataset(&fixture("tests/fixtures/synthetic.csv"), 1).unwrap();
    let fresh = synthetic::synthetic_dataset(600, 1);
    assert_eq!(ds.torques, fresh.torques);
    assert_eq!(ds.grf, fresh.grf);
    // The GRF map has memory, as its documented formula says (data::synthetic):
    // g_l(t) = 12·softplus(d_l(t) + 0.6·d_l(t − 2) − 0.5), d_l = 0.5·τ_h2 + τ_k of leg l. Inverting
    // softplus on the file's GRFs recovers the term two samples back, and not one sample back.
    assert!(ds.grf.iter().all(|g| *g >= 0.0));
    for leg in 0..4 {
        let d = |t: usize| 0.5 * ds.torques[[t, 3 * leg + 1]] + ds.torques[[t, 3 * leg + 2]];
        let (mut worst, mut lag1) = (0.0f64, 0.0f64);
        for t in 2..ds.len() {
            let x = (ds.grf[[t, leg]] / 12.0).exp_m1().ln();
            let memory = x - d(t) + 0.5;
            worst = worst.max((memory - 0.6 * d(t - 2)).abs());
            lag1 = lag1.max((memory - 0.6 * d(t - 1)).abs());
        }
        assert!(worst < 1e-9, "leg {leg}: the GRF is not 12·softplus(d(t) + 0.6·d(t−2) − 0.5) (off by {worst})");
        assert!(lag1 > 0.1, "leg {leg}: the memory term is indistinguishable from one sample back ({lag1})");
    }
}
