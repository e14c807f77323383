//! Part 2 of the thesis: grasping under object-pose uncertainty (Ch. 6–7).
//!
//! One trial runs each strategy on the same perceived scenario: plan a
//! reach-to-grasp under the belief ([`planning`]), execute it in MuJoCo and
//! watch for contacts ([`execution`]), update the belief on a contact
//! ([`crate::belief`]) and re-plan, or squeeze and lift.
//!
//! * [`strategy`]: ELEMENTARY, MYCROFT and IR3ne as values of
//!   [`strategy::Strategy`], and the records of their iterations.
//! * [`scenario`]: one placed object, its perception and the planning inputs.
//! * [`episode`]: the plan → execute → sense → update loop (Alg. 5).
//! * [`trial`]: every strategy on one scenario.
//! * [`holding`]: the fingers a target grasp holds its object with
//!   (the terminal condition's finger test).
//! * [`check`]: what `spamplan object check` measures of a new object.
pub mod check;
pub mod episode;
pub mod execution;
pub mod holding;
pub mod planning;
pub mod scenario;
pub mod scoring;
pub mod strategy;
pub mod synthesis;
pub mod trial;
