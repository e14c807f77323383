//! The safe layer over MuJoCo 2.2.2 — the only module with `unsafe`.
//!
//! * [`Model`] — compiled model, `Send + Sync`, shared read-only (`Arc<Model>`).
//! * [`Data`] — one simulation state per thread (`Send`, not `Sync`).
//! * Errors: `mju_error` anywhere inside a call becomes `Err(MjError::Engine)` and
//!   the process lives on; warnings raised during a call become `Err(MjError::Warning)`.
//!   Either marks the `Data` poisoned until `reset`/`restore`.
//!
//! ```
//! use std::sync::Arc;
//! use spamplan::mujoco::{Data, Model, ObjKind};
//!
//! let xml = r#"<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
//!   <body name="ball" pos="0 0 .5"><freejoint/><geom size=".05"/></body>
//! </worldbody></mujoco>"#;
//! let model = Arc::new(Model::from_xml_str(xml, "ball.xml")?);
//! let ball = model.id(ObjKind::Body, "ball")?;
//! let mut data = Data::new(model)?;
//! data.step_n(100)?; // 0.2 s of free fall
//! data.forward()?;
//! let z = data.body_pose(ball)?.translation.z;
//! assert!((z - (0.5 - 0.5 * 9.81 * 0.2f64.powi(2))).abs() < 0.01);
//! # Ok::<(), spamplan::mujoco::MjError>(())
//! ```
// The crate root denies unsafe code; the FFI layer is the one exception.
#![allow(unsafe_code)]

mod collision;
mod data;
mod error;
pub mod ffi;
mod handlers;
pub mod mjcf_numbers;
mod model;
pub mod version;

pub use data::{quat_from_mj, quat_to_mj, Contact, Data, State, WARNING_NAMES};
pub use error::{MjError, MjResult};
pub use model::{JointType, Model, ObjKind};

/// Raises `mju_error` with `msg` inside a guarded call: for testing the error path.
pub fn raise_test_error(msg: &str) -> MjResult<()> {
    let c = std::ffi::CString::new(msg)
        .map_err(|_| MjError::InvalidArgument("NUL in message".into()))?;
    // SAFETY: `c` is NUL-terminated; mju_error does not return (our hook unwinds).
    handlers::guard("mju_error", || unsafe { ffi::mju_error(c.as_ptr()) })
}
