//! Every picture the commands draw (plotters, bitmap backend), and the style
//! they share. The benchmark's charts are in [`crate::bench::charts`].
//!
//! * [`style`]: the font and the colour palette.
//! * [`push_trial`]: `spamplan push`'s solution picture.
//! * [`perception`]: `spamplan perceive`'s clouds and estimate.
//! * [`belief`]: the grasp belief before and after an update.
//! * [`plan`]: `spamplan plan`'s planned paths.
//! * [`hand_check`]: `spamplan object check`'s hand at the target grasp.

pub mod belief;
pub mod hand_check;
pub mod perception;
pub mod plan;
pub mod push_trial;
pub mod style;
