//! A small spiking simulator with NEST 3.10's exact per-step semantics (docs/nest-semantics.md §1.1–1.10,
//! §3): one engine, NEST's update cycle written once, and neuron models behind one trait, as NEST
//! has one kernel and many models. The paper's LSM (`izhikevich`) and Maass's column
//! (`iaf_psc_exp`) are networks built on it (`crate::reservoir`). Comparing it with NEST (replay
//! of a NEST reference directory, export of a network) is `crate::nest`.
//!
//! Layout, NEST style, one concern per file:
//!
//! | file | what | reference |
//! |---|---|---|
//! | [`time`] | 0.1 ms grid, integer steps/stamps, delay rounding `floor(d/h + 0.5)`, the never-delivered last `min_delay` slice | §1.1 |
//! | [`ring`] | ring buffers: dense slot-major rows, and sparse per-slot spike event lists (used) | §1.1 |
//! | [`model`] | the neuron-model trait: shared constants, per-neuron arrays, receptors, one update per step | §1.10 |
//! | [`lanes`] | the vectorised pass of a lane function over a population, in blocks without overlap checks | §1.10 |
//! | [`izhikevich`] | `izhikevich`: forward Euler in NEST's operation order | §1.2 |
//! | [`iaf_psc_exp`] | `iaf_psc_exp`: exact integration, two receptors (excitatory, inhibitory) | §3.1 |
//! | [`step_current`] | `step_current_generator` | §1.3 |
//! | [`current_input`] | generator currents, event-driven (bit-identical to per-step events) | §1.3 |
//! | [`static_synapse`] | `static_synapse` | §1.4 |
//! | [`poisson`] | `poisson_generator`: an independent train per target, with multiplicity | §1.5 |
//! | [`tsodyks`] | `tsodyks_synapse` (3-state Tsodyks–Uziel–Markram) | §1.6 |
//! | [`draw`] | parameter draws: NEST-3 redraw normal, uniform, normal | §1.7 |
//! | [`connect`] | connection rules: fixed in/out-degree, one-to-one, all-to-all | §1.8 |
//! | [`network`] | the built network: CSR outgoing synapse lists, devices | §1.10 |
//! | [`event_queue`] | pending source events taken step by step in ascending id order (a timing wheel) | §1.5 |
//! | [`fired`] | the spike scan of the flags a pass set | §1.10 |
//! | [`engine`] | the run state and NEST's update cycle for any model, advanced in pieces for streaming; compiled per SIMD level | §1.10 |
//! | [`batch`] | K independent runs in one loop, neuron state as one structure of arrays, each run bit-identical to its own | §1.10 |
//! | [`sim`] | whole runs and the [`sim::Observer`] hook (recording costs nothing when off) | §1.9, §1.10 |
//! | [`input_tally`] | the input each neuron receives per source group, from the engine's deliveries | §1.10 |
//! | [`liquid_state`] | window-sum and last-spike (eq. 5) readout states | §1.9 |
//!
//! The update cycle (generators, spike rings by receptor, the slice's deliveries, the
//! never-delivered last slice) is described in [`engine`].

pub mod batch;
pub mod connect;
pub mod current_input;
pub mod draw;
pub mod engine;
pub mod event_queue;
pub mod fired;
pub mod fork;
pub mod iaf_psc_alpha;
pub mod input_tally;
pub mod iaf_psc_exp;
pub mod izhikevich;
pub mod lanes;
pub mod liquid_state;
pub mod model;
pub mod network;
pub mod poisson;
pub mod ring;
pub mod sim;
pub mod static_synapse;
pub mod step_current;
pub mod time;
pub mod tsodyks;
