//! Rendering: terminal tables now; the results store, CSV tables, SVG figures and REPORT.md
//! build on the same metrics types.

pub mod console;
