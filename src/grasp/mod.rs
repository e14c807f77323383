//! Grasp planning for informational effects (Chapters 6–7): point-cloud
//! collision (Alg. 6–8), the contact observation model (§6.4.1), planning
//! hypotheses (§6.3.1), the A* cost (eqs. 6.4–6.7) and the hierarchical PRM
//! (§6.4.3).

pub mod collision;
pub mod cost;
pub mod hypotheses;
pub mod observation;
pub mod prm;
pub mod shapes;
