//! Optimising the law of deformation (paper section 3): the design variables
//! D = {A, alpha, lambda, T} of gait law 1 in a box, an evaluation that swims
//! each gait until its cycle averages are stabilised (docs/model.md §8), a
//! cost (eta_f by default), a real-coded genetic algorithm and a bounded
//! Nelder-Mead simplex to finish, as in the paper.
//!
//! Both optimisers minimise a [`Loss`]; the driver passes minus the merit.
//!
//! [`calibrate`] is the paper's identification of the fluid-load coefficients
//! (section 2.2) from glide and steady-swimming data.
pub mod calibrate;
pub mod cost;
pub mod design;
pub mod evaluate;
pub mod genetic;
pub mod report;
pub mod run;
pub mod shapes;
pub mod simplex;

/// A loss to minimise; None marks an infeasible point (a failed or unconverged
/// evaluation), which ranks below every feasible one.
pub type Loss = Option<f64>;

pub use cost::Cost;
pub use design::{Bounds, Design};
pub use evaluate::{Evaluation, EvaluationSettings, GaitMetrics, Status, evaluate};
pub use genetic::GaSettings;
pub use report::{DesignReport, Report};
pub use run::{OptimisationResult, OptimisationSettings, Phase, Progress, optimise};
pub use simplex::SimplexSettings;
