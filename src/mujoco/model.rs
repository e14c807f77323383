//! `Model`: an owned, compiled `mjModel`, shared read-only across threads.

use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int};
use std::path::{Path, PathBuf};
use std::ptr::NonNull;

use super::error::{MjError, MjResult};
use super::{ffi, handlers, mjcf_numbers, version};

/// Kinds of named MuJoCo objects we look up by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjKind {
    Body,
    Joint,
    Geom,
    Site,
    Actuator,
    Sensor,
}

impl ObjKind {
    pub fn name(self) -> &'static str {
        match self {
            ObjKind::Body => "body",
            ObjKind::Joint => "joint",
            ObjKind::Geom => "geom",
            ObjKind::Site => "site",
            ObjKind::Actuator => "actuator",
            ObjKind::Sensor => "sensor",
        }
    }

    fn raw(self) -> c_int {
        (match self {
            ObjKind::Body => ffi::mjtObj_::mjOBJ_BODY,
            ObjKind::Joint => ffi::mjtObj_::mjOBJ_JOINT,
            ObjKind::Geom => ffi::mjtObj_::mjOBJ_GEOM,
            ObjKind::Site => ffi::mjtObj_::mjOBJ_SITE,
            ObjKind::Actuator => ffi::mjtObj_::mjOBJ_ACTUATOR,
            ObjKind::Sensor => ffi::mjtObj_::mjOBJ_SENSOR,
        }) as c_int
    }

    fn count(self, m: &ffi::mjModel) -> c_int {
        match self {
            ObjKind::Body => m.nbody,
            ObjKind::Joint => m.njnt,
            ObjKind::Geom => m.ngeom,
            ObjKind::Site => m.nsite,
            ObjKind::Actuator => m.nu,
            ObjKind::Sensor => m.nsensor,
        }
    }
}

/// Joint types, as `mjtJoint`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    Free,
    Ball,
    Slide,
    Hinge,
}

/// A compiled MuJoCo model. Immutable once shared (wrap it in an `Arc`);
/// the `*_mut` accessors exist for perturbing a model before it is shared.
pub struct Model {
    ptr: NonNull<ffi::mjModel>,
    source: String,
}

// SAFETY: an mjModel is never written by MuJoCo's simulation functions (they take
// `const mjModel*`); our only writers take `&mut self`, so shared access is read-only.
unsafe impl Send for Model {}
// SAFETY: see above — concurrent reads of an mjModel are what MuJoCo documents as safe.
unsafe impl Sync for Model {}

const ERR_LEN: usize = 1024;

fn c_path(path: &Path) -> MjResult<CString> {
    CString::new(path.to_string_lossy().as_bytes()).map_err(|_| MjError::Load {
        file: path.to_path_buf(),
        reason: "path contains a NUL byte".into(),
    })
}

fn error_text(buf: &[c_char]) -> String {
    // SAFETY: the buffer is zero-initialised and MuJoCo writes a NUL-terminated string
    // shorter than the size we passed, so a NUL always lies inside `buf`.
    let s = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
    let s = s.trim();
    if s.is_empty() {
        "unknown error (MuJoCo gave no message)".to_string()
    } else {
        s.replace('\n', " ")
    }
}

impl Model {
    /// Loads and compiles an MJCF (or URDF) file.
    pub fn from_file(path: impl AsRef<Path>) -> MjResult<Model> {
        version::check()?;
        let path = path.as_ref();
        if !path.is_file() {
            return Err(MjError::Load {
                file: path.to_path_buf(),
                reason: "file not found".into(),
            });
        }
        if let Some(bad) = std::fs::read_to_string(path)
            .ok()
            .and_then(|t| mjcf_numbers::first_bad_number(&t))
        {
            return Err(MjError::Load {
                file: path.to_path_buf(),
                reason: bad,
            });
        }
        let cpath = c_path(path)?;
        let mut err = vec![0 as c_char; ERR_LEN];
        let raw = handlers::guard("mj_loadXML", || {
            // SAFETY: `cpath` is NUL-terminated, a null VFS means "read from disk", and
            // `err` is writable for ERR_LEN bytes.
            unsafe {
                ffi::mj_loadXML(
                    cpath.as_ptr(),
                    std::ptr::null(),
                    err.as_mut_ptr(),
                    ERR_LEN as c_int,
                )
            }
        })
        .map_err(|e| MjError::Load {
            file: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        match NonNull::new(raw) {
            Some(ptr) => Ok(Model {
                ptr,
                source: path.display().to_string(),
            }),
            None => Err(MjError::Load {
                file: path.to_path_buf(),
                reason: error_text(&err),
            }),
        }
    }

    /// Compiles MJCF text held in memory. `name` (e.g. "scene.xml") names it in errors.
    /// Files referenced by the text (includes, meshes) are not available.
    pub fn from_xml_str(xml: &str, name: &str) -> MjResult<Model> {
        version::check()?;
        let load_err = |reason: String| MjError::Load {
            file: PathBuf::from(name),
            reason,
        };
        if let Some(bad) = mjcf_numbers::first_bad_number(xml) {
            return Err(load_err(bad));
        }
        let vname = if name.ends_with(".xml") {
            name.rsplit('/').next().unwrap_or(name).to_string()
        } else {
            "model.xml".to_string()
        };
        let cname = CString::new(vname).map_err(|_| load_err("name contains a NUL".into()))?;
        let bytes = xml.as_bytes();
        let size = c_int::try_from(bytes.len()).map_err(|_| load_err("XML too large".into()))?;
        // The VFS is ~2 MB: build it zeroed on the heap, never on the stack.
        let mut vfs: Box<ffi::mjVFS> = zeroed_box();
        let mut err = vec![0 as c_char; ERR_LEN];
        let raw = handlers::guard("mj_loadXML", || {
            // SAFETY: `vfs` is a valid, exclusively owned mjVFS; after mj_makeEmptyFileVFS
            // succeeds, slot nfile-1 owns a buffer of exactly `size` bytes that we fill.
            unsafe {
                ffi::mj_defaultVFS(&mut *vfs);
                if ffi::mj_makeEmptyFileVFS(&mut *vfs, cname.as_ptr(), size) != 0 {
                    return Err("cannot allocate the in-memory file".to_string());
                }
                let slot = (vfs.nfile - 1) as usize;
                std::ptr::copy_nonoverlapping(
                    bytes.as_ptr(),
                    vfs.filedata[slot] as *mut u8,
                    bytes.len(),
                );
                let m = ffi::mj_loadXML(cname.as_ptr(), &*vfs, err.as_mut_ptr(), ERR_LEN as c_int);
                ffi::mj_deleteVFS(&mut *vfs);
                Ok(m)
            }
        })
        .map_err(|e| load_err(e.to_string()))?
        .map_err(load_err)?;
        match NonNull::new(raw) {
            Some(ptr) => Ok(Model {
                ptr,
                source: name.to_string(),
            }),
            None => Err(load_err(error_text(&err))),
        }
    }

    /// Where the model came from (file path or the name given to `from_xml_str`).
    pub fn source(&self) -> &str {
        &self.source
    }

    pub(crate) fn raw(&self) -> &ffi::mjModel {
        // SAFETY: `ptr` came from mj_loadXML/mj_copyModel and lives until Drop.
        unsafe { self.ptr.as_ref() }
    }

    pub(crate) fn as_ptr(&self) -> *const ffi::mjModel {
        self.ptr.as_ptr()
    }

    /// Name → id. Errors name the kind, the name and the model.
    pub fn id(&self, kind: ObjKind, name: &str) -> MjResult<usize> {
        let not_found = || MjError::NameNotFound {
            kind: kind.name(),
            name: name.to_string(),
            model: self.source.clone(),
        };
        let cname = CString::new(name).map_err(|_| not_found())?;
        // SAFETY: model pointer valid; `cname` NUL-terminated; mj_name2id only reads.
        let id = unsafe { ffi::mj_name2id(self.as_ptr(), kind.raw(), cname.as_ptr()) };
        if id < 0 {
            Err(not_found())
        } else {
            Ok(id as usize)
        }
    }

    /// Id → name (None for unnamed objects or ids out of range).
    pub fn name(&self, kind: ObjKind, id: usize) -> Option<String> {
        if id >= kind.count(self.raw()) as usize {
            return None;
        }
        // SAFETY: id checked against the object count; mj_id2name returns null or a
        // pointer into the model's name buffer.
        let p = unsafe { ffi::mj_id2name(self.as_ptr(), kind.raw(), id as c_int) };
        if p.is_null() {
            None
        } else {
            // SAFETY: names in the model buffer are NUL-terminated.
            Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        }
    }

    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }
    pub fn na(&self) -> usize {
        self.raw().na as usize
    }
    pub fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }
    pub fn njnt(&self) -> usize {
        self.raw().njnt as usize
    }
    pub fn ngeom(&self) -> usize {
        self.raw().ngeom as usize
    }
    pub fn nsite(&self) -> usize {
        self.raw().nsite as usize
    }
    pub fn nsensor(&self) -> usize {
        self.raw().nsensor as usize
    }
    pub fn nsensordata(&self) -> usize {
        self.raw().nsensordata as usize
    }
    pub fn nmocap(&self) -> usize {
        self.raw().nmocap as usize
    }
    pub fn neq(&self) -> usize {
        self.raw().neq as usize
    }
    /// Simulation timestep in seconds.
    pub fn timestep(&self) -> f64 {
        self.raw().opt.timestep
    }
    pub fn set_timestep(&mut self, dt: f64) -> MjResult<()> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(MjError::InvalidArgument(format!(
                "timestep {dt} must be > 0"
            )));
        }
        self.raw_mut().opt.timestep = dt;
        Ok(())
    }
    /// Gravity vector (m/s²).
    pub fn gravity(&self) -> [f64; 3] {
        self.raw().opt.gravity
    }
    /// Explicit `<contact><pair>` definitions (they bypass contype/conaffinity).
    pub fn npair(&self) -> usize {
        self.raw().npair as usize
    }
    /// Whether `<option><flag override="enable">` replaces contact margins.
    pub fn contact_override(&self) -> bool {
        self.raw().opt.enableflags & ffi::mjtEnableBit_::mjENBL_OVERRIDE as i32 != 0
    }

    fn raw_mut(&mut self) -> &mut ffi::mjModel {
        // SAFETY: `&mut self` guarantees exclusive access to the model.
        unsafe { self.ptr.as_mut() }
    }
}

/// Typed read-only views of model arrays, bounds from the model's own counts.
macro_rules! model_slices {
    ($( $(#[$doc:meta])* $name:ident : $ty:ty = $field:ident [ $count:ident * $w:expr ] ;)*) => {
        impl Model {
            $(
                $(#[$doc])*
                pub fn $name(&self) -> &[$ty] {
                    let m = self.raw();
                    let len = m.$count as usize * $w;
                    if len == 0 || m.$field.is_null() {
                        return &[];
                    }
                    // SAFETY: MuJoCo allocates `$field` with `$count * $w` elements for
                    // the model's lifetime (see mjmodel.h); the borrow is tied to &self.
                    unsafe { std::slice::from_raw_parts(m.$field as *const $ty, len) }
                }
            )*
        }
    };
}

model_slices! {
    /// Joint type per joint (`mjtJoint`).
    jnt_type_raw: c_int = jnt_type[njnt * 1];
    jnt_qposadr: c_int = jnt_qposadr[njnt * 1];
    jnt_dofadr: c_int = jnt_dofadr[njnt * 1];
    jnt_bodyid: c_int = jnt_bodyid[njnt * 1];
    jnt_limited: u8 = jnt_limited[njnt * 1];
    /// Joint ranges (lo, hi) per joint.
    jnt_range: f64 = jnt_range[njnt * 2];
    body_parentid: c_int = body_parentid[nbody * 1];
    body_jntadr: c_int = body_jntadr[nbody * 1];
    body_jntnum: c_int = body_jntnum[nbody * 1];
    body_dofadr: c_int = body_dofadr[nbody * 1];
    body_mocapid: c_int = body_mocapid[nbody * 1];
    body_mass: f64 = body_mass[nbody * 1];
    body_rootid: c_int = body_rootid[nbody * 1];
    /// Id of the body each body is welded to (0: static, welded to the world).
    body_weldid: c_int = body_weldid[nbody * 1];
    geom_bodyid: c_int = geom_bodyid[ngeom * 1];
    geom_type: c_int = geom_type[ngeom * 1];
    /// Geom size parameters (3 per geom, meaning depends on type).
    geom_size: f64 = geom_size[ngeom * 3];
    geom_pos: f64 = geom_pos[ngeom * 3];
    geom_quat: f64 = geom_quat[ngeom * 4];
    /// Sliding, torsional, rolling friction per geom.
    geom_friction: f64 = geom_friction[ngeom * 3];
    /// Radius of each geom's bounding sphere about its frame (0 for planes).
    geom_rbound: f64 = geom_rbound[ngeom * 1];
    /// Contact margin per geom (contacts are made below this distance).
    geom_margin: f64 = geom_margin[ngeom * 1];
    geom_group: c_int = geom_group[ngeom * 1];
    geom_contype: c_int = geom_contype[ngeom * 1];
    geom_conaffinity: c_int = geom_conaffinity[ngeom * 1];
    site_bodyid: c_int = site_bodyid[nsite * 1];
    actuator_ctrlrange: f64 = actuator_ctrlrange[nu * 2];
    actuator_trnid: c_int = actuator_trnid[nu * 2];
    sensor_type: c_int = sensor_type[nsensor * 1];
    sensor_adr: c_int = sensor_adr[nsensor * 1];
    sensor_dim: c_int = sensor_dim[nsensor * 1];
    /// Initial configuration (`qpos0`).
    qpos0: f64 = qpos0[nq * 1];
}

impl Model {
    /// Joint type of joint `id`.
    pub fn joint_type(&self, id: usize) -> Option<JointType> {
        let t = *self.jnt_type_raw().get(id)? as u32;
        Some(match t {
            ffi::mjtJoint_::mjJNT_FREE => JointType::Free,
            ffi::mjtJoint_::mjJNT_BALL => JointType::Ball,
            ffi::mjtJoint_::mjJNT_SLIDE => JointType::Slide,
            _ => JointType::Hinge,
        })
    }

    /// Whether geom `id` is an (infinite) plane.
    pub fn geom_is_plane(&self, id: usize) -> bool {
        self.geom_type()
            .get(id)
            .is_some_and(|&t| t as u32 == ffi::mjtGeom_::mjGEOM_PLANE)
    }

    /// Mutable sliding/torsional/rolling friction per geom (3 per geom), for
    /// perturbing a model before it is shared.
    pub fn geom_friction_mut(&mut self) -> &mut [f64] {
        let m = self.raw_mut();
        let len = m.ngeom as usize * 3;
        if len == 0 {
            return &mut [];
        }
        // SAFETY: geom_friction holds ngeom*3 doubles; &mut self gives exclusive access.
        unsafe { std::slice::from_raw_parts_mut(m.geom_friction, len) }
    }

    /// Mutable body masses, for perturbing a model before it is shared. Inertia is
    /// left unchanged, so scale it with [`Model::scale_body_mass`] instead where it matters.
    pub fn scale_body_mass(&mut self, body: usize, factor: f64) -> MjResult<()> {
        let m = self.raw_mut();
        if body >= m.nbody as usize || !(factor > 0.0 && factor.is_finite()) {
            return Err(MjError::InvalidArgument(format!(
                "scale_body_mass(body {body}, factor {factor})"
            )));
        }
        // SAFETY: `body` < nbody; body_mass has nbody and body_inertia nbody*3 doubles;
        // &mut self gives exclusive access.
        unsafe {
            *m.body_mass.add(body) *= factor;
            for k in 0..3 {
                *m.body_inertia.add(body * 3 + k) *= factor;
            }
        }
        Ok(())
    }
}

impl Clone for Model {
    fn clone(&self) -> Model {
        // SAFETY: copying from a valid model into a freshly allocated one.
        let raw = handlers::guard("mj_copyModel", || unsafe {
            ffi::mj_copyModel(std::ptr::null_mut(), self.as_ptr())
        });
        let ptr = raw
            .ok()
            .and_then(NonNull::new)
            .expect("mj_copyModel failed: out of memory");
        Model {
            ptr,
            source: self.source.clone(),
        }
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: we own the model; no Data outlives it (each Data holds an Arc<Model>).
        unsafe { ffi::mj_deleteModel(self.ptr.as_ptr()) }
    }
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("source", &self.source)
            .field("nq", &self.nq())
            .field("nv", &self.nv())
            .field("nbody", &self.nbody())
            .finish()
    }
}

fn zeroed_box<T>() -> Box<T> {
    let layout = std::alloc::Layout::new::<T>();
    // SAFETY: T = mjVFS is plain old data for which all-zero bytes are a valid value;
    // the allocation has T's layout and is handed to Box, which frees it with that layout.
    unsafe {
        let p = std::alloc::alloc_zeroed(layout) as *mut T;
        if p.is_null() {
            std::alloc::handle_alloc_error(layout);
        }
        Box::from_raw(p)
    }
}

// Arrays the Katana pusher needs to read where its base is mounted
// (src/push/katana.rs); same bounds rule as above.
model_slices! {
    /// Body frame offsets from the parent body (nbody × 3), m.
    body_pos: f64 = body_pos[nbody * 3];
}
