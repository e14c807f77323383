//! spamplan — "Planning Simultaneous Perception and Manipulation" (PhD thesis, 2016)
//! brought to MuJoCo 2.2.2: push planning for physical effects (Ch. 5) and
//! grasp planning for informational effects (Ch. 6–7), with the benchmark that
//! reproduces the thesis's figures.

pub mod app;
pub mod bench;
pub mod cli;
pub mod geometry;
pub mod grasp;
pub mod mujoco;
pub mod push;
pub mod scenes;
