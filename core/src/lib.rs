//! # cpg-biped core
//!
//! The CPG-coupled Taga (1991) biped and the CPG-actor-critic of Mori, Nakamura, Sato &
//! Ishii (AAAI 2004). Equations and constants follow docs/model.md;
//! comments cite its sections and the paper's equation numbers.
//!
//! Modules are named after what they hold: [`body`] (linkage dynamics), [`contact`]
//! (ground), [`terrain`], [`oscillator`] (basic CPG and torques), [`actor`] (feedback,
//! policy), [`cost`], [`model`] (the derived constants), [`dynamics`] (eq. 6 and its RK4
//! step, generic over [`lanes`]: one trial, or four in SIMD lanes), [`sim`] (the coupled
//! system, control), [`lane_trials`] (trials in SIMD lanes), [`gait`] (metrics), [`run`]
//! (whole runs), [`learner`] (the learners), [`evaluate`] (test tasks, pushes, the learners'
//! walk), [`robustness`] (slopes, rough ground and pushes in one report), [`stability`]
//! (the gait's Floquet multipliers), [`best_window`] (the best stretch of a learning
//! curve), [`options`] (the model choices every front-end makes, errors named as each
//! front-end's user writes them), [`theta_file`] (θ files, read and checked). No I/O
//! happens here; everything builds for wasm32. docs/architecture.md says where each
//! concept lives.

pub mod actor;
pub mod best_window;
pub mod body;
pub mod contact;
pub mod cost;
pub mod dynamics;
pub mod error;
pub mod evaluate;
pub mod gait;
pub mod golden;
mod keyed;
pub mod lane_trials;
pub mod lanes;
pub mod learner;
pub mod model;
pub mod options;
pub mod oscillator;
pub mod params;
pub mod robustness;
pub mod run;
pub mod sim;
pub mod stability;
pub mod terrain;
pub mod theta_file;

pub use actor::{Theta, ThetaPreset};
pub use error::{Error, Result};
pub use params::{KneeStop, ModelParams};
pub use sim::{Control, SimState, Simulation, StepOutcome};
pub use terrain::Terrain;
