//! spamplan — "Planning Simultaneous Perception and Manipulation" (PhD thesis, 2016)
//! on MuJoCo 2.2.2: push planning for physical effects (Ch. 5) and grasp
//! planning for informational effects (Ch. 6–7), with the benchmark that
//! reproduces the thesis's figures.
//!
//! Layers, each using only those listed before it:
//! [`mujoco`] (the FFI layer), [`geometry`], [`seed`] → [`world`] →
//! [`belief`] → [`perception`] → [`push`], [`grasp`] → [`plot`], [`bench`](mod@bench) →
//! [`app`] (with [`cli`], the command-line types).
#![deny(unsafe_code)]

pub mod app;
pub mod belief;
pub mod bench;
pub mod cli;
pub mod geometry;
pub mod grasp;
pub mod mujoco;
pub mod perception;
pub mod planner_status;
pub mod plot;
pub mod push;
pub mod seed;
pub mod world;
