//! Pushing for physical effects (thesis Ch. 5): a global RRT over object poses
//! whose edges are found by a local planner that tries N random straight pushes
//! in MuJoCo and keeps the best.

pub mod katana;
pub mod pusher;

pub use katana::Katana;
pub use pusher::Pusher;
