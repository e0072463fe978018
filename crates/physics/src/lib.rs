//! The swimmer model of docs/model.md §1 to §10 and §3-D 1 to 10 (the planar model and its extension to 3-D), one
//! module per concern: frames and attitude (section 1), geometry (2), gait (3),
//! kinematics (4), fluid loads (5), dynamics (6), internal loads (7), cycle
//! averages (8), integration (docs/model.md §9), over the small 3-D math of
//! [`math`], generic over the scalar type.
pub mod attitude;
pub mod cycle;
pub mod dynamics;
pub mod envelope;
mod error;
pub mod fluid;
pub mod gait;
pub mod geometry;
pub mod integrator;
pub mod jet;
pub mod kinematics;
pub mod layout;
pub mod loads;
pub mod math;
pub mod outputs;
pub mod params;
pub mod profile;
mod stable;
pub mod swimmer;

pub use cycle::CycleMetrics;
pub use envelope::Envelope;
pub use error::ModelError;
pub use outputs::Outputs;
pub use params::{GaitInputs, GaitLaw, Params, Tunables};
pub use stable::{StabilityCriterion, StableSwim};
pub use swimmer::{Diagnostics, Snapshot, Swimmer};
