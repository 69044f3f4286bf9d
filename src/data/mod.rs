//! Datasets: the channel layout, the in-memory type, CSV + JSON-sidecar I/O, the chronological
//! split, target normalisation and input encodings.

pub mod channels;
pub mod csv;
pub mod dataset;
pub mod encoding;
pub mod normalise;
pub mod split;
pub mod synthetic;
pub mod timing;

pub use dataset::Dataset;
