//! The robot's belief over the object pose (thesis §6.3): weighted particles
//! from perception, the planning hypotheses drawn from them (§6.3.1), the
//! contact observation model (§6.4.1) and the Bayesian update on contact
//! (§6.4.2, Alg. 5's belief step).
//!
//! * [`particles`]: [`Belief`], [`Particle`] and their [`Spread`].
//! * [`hypotheses`]: the k planning hypotheses around the estimate.
//! * [`observation`]: the contact likelihood shared by planner and filter.
//! * [`update`]: the particle-filter update from a contact reading.
//! * [`kernel`]: its resampling and the kernel that moves each copy.
//! * [`table`]: the table as a constraint: hypotheses rest on it.
//! * [`prior`]: what perception said, as a density over poses at rest.
//! * [`history`]: every reading the belief was updated with.
//! * [`moves`]: the resample-move step, target prior × history.
//! * [`reset`]: the filter checked against the prior × history, reset to it when depleted.

pub mod history;
pub mod hypotheses;
pub mod kernel;
pub mod moves;
pub mod observation;
pub mod particles;
pub mod prior;
pub mod reset;
pub mod table;
pub mod update;

pub use particles::{Belief, Particle, Spread};
