//! Graspable objects: an MJCF fragment `NAME.xml` plus its target grasp
//! `NAME.grasp.toml` (thesis Sec. 7.4.2, Fig. 7.3).
//!
//! A bare name is looked up in the objects directory (`mjcf/objects/`); a path to
//! any `NAME.xml` works too, with `NAME.grasp.toml` beside it, so a user's own
//! object needs no code change.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::world::joints::NUM_HAND;

/// The 15 actuated hand joints by name (radians). Field order = [`crate::world::joints::HAND_JOINTS`].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandJoints {
    pub thumb_abd: f64,
    pub thumb_prox: f64,
    pub thumb_mid: f64,
    pub index_abd: f64,
    pub index_prox: f64,
    pub index_mid: f64,
    pub middle_abd: f64,
    pub middle_prox: f64,
    pub middle_mid: f64,
    pub ring_abd: f64,
    pub ring_prox: f64,
    pub ring_mid: f64,
    pub little_abd: f64,
    pub little_prox: f64,
    pub little_mid: f64,
}

impl HandJoints {
    /// From values in the fixed order of [`crate::world::joints::HAND_JOINTS`].
    pub fn from_array(q: &[f64; NUM_HAND]) -> HandJoints {
        HandJoints {
            thumb_abd: q[0],
            thumb_prox: q[1],
            thumb_mid: q[2],
            index_abd: q[3],
            index_prox: q[4],
            index_mid: q[5],
            middle_abd: q[6],
            middle_prox: q[7],
            middle_mid: q[8],
            ring_abd: q[9],
            ring_prox: q[10],
            ring_mid: q[11],
            little_abd: q[12],
            little_prox: q[13],
            little_mid: q[14],
        }
    }

    /// The values in the fixed order of [`crate::world::joints::HAND_JOINTS`].
    pub fn to_array(&self) -> [f64; NUM_HAND] {
        [
            self.thumb_abd,
            self.thumb_prox,
            self.thumb_mid,
            self.index_abd,
            self.index_prox,
            self.index_mid,
            self.middle_abd,
            self.middle_prox,
            self.middle_mid,
            self.ring_abd,
            self.ring_prox,
            self.ring_mid,
            self.little_abd,
            self.little_prox,
            self.little_mid,
        ]
    }
}

/// The target grasp: wrist (hand_base frame) pose in the object frame + hand joints.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grasp {
    /// Wrist position in the object frame (m).
    pub wrist_pos: [f64; 3],
    /// Wrist orientation in the object frame, unit quaternion (w, x, y, z).
    pub wrist_quat: [f64; 4],
    pub joints: HandJoints,
}

/// The pre-grasp: the grasp's wrist moved by `wrist_offset`, hand open.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreGrasp {
    /// Offset of the wrist from the grasp wrist, object frame (m).
    pub wrist_offset: [f64; 3],
    pub joints: HandJoints,
}

/// Wrist positions and offsets farther than this from the object's origin (m)
/// are not a grasp of a table-top object.
pub const MAX_WRIST_DISTANCE: f64 = 1.0;

/// More model views than this add nothing but time.
pub const MAX_MODEL_VIEWS: u32 = 64;

/// Contents of `NAME.grasp.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSpec {
    /// Single views merged into the model cloud (Sec. 7.4.2: 7; 5 for the coke bottle).
    pub model_views: u32,
    pub grasp: Grasp,
    pub pregrasp: PreGrasp,
    /// The fingers the target grasp holds the object with (order of
    /// [`crate::world::joints::FINGERS`]), measured in MuJoCo at run time
    /// (`crate::grasp::holding`), never read from the file; None until
    /// measured.
    #[serde(skip)]
    pub holding: Option<[bool; 5]>,
}

impl GraspSpec {
    /// Parses grasp-file text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<GraspSpec> {
        let spec: GraspSpec = toml::from_str(text)
            .with_context(|| format!("grasp file {}: invalid or missing field", file.display()))?;
        let q = spec.grasp.wrist_quat;
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !(n > 1e-6 && n.is_finite()) {
            bail!(
                "grasp file {}: field grasp.wrist_quat is not a rotation (norm {n})",
                file.display()
            );
        }
        if spec.model_views == 0 {
            bail!(
                "grasp file {}: field model_views must be >= 1",
                file.display()
            );
        }
        if spec.model_views > MAX_MODEL_VIEWS {
            bail!(
                "grasp file {}: field model_views = {} is more than {MAX_MODEL_VIEWS} views",
                file.display(),
                spec.model_views
            );
        }
        for (field, value, unit, limit) in spec.numbers() {
            if !value.is_finite() || value.abs() > limit {
                bail!(
                    "grasp file {}: field {field} = {value} {unit} is not a finite number within ±{limit} {unit}",
                    file.display()
                );
            }
        }
        Ok(spec)
    }

    /// Every number of the file: (field, value, unit, the bound on |value|).
    fn numbers(&self) -> Vec<(String, f64, &'static str, f64)> {
        let mut out = Vec::new();
        for (i, v) in self.grasp.wrist_pos.iter().enumerate() {
            out.push((format!("grasp.wrist_pos[{i}]"), *v, "m", MAX_WRIST_DISTANCE));
        }
        for (i, v) in self.grasp.wrist_quat.iter().enumerate() {
            out.push((format!("grasp.wrist_quat[{i}]"), *v, "", 1e6));
        }
        for (i, v) in self.pregrasp.wrist_offset.iter().enumerate() {
            out.push((
                format!("pregrasp.wrist_offset[{i}]"),
                *v,
                "m",
                MAX_WRIST_DISTANCE,
            ));
        }
        for (table, joints) in [
            ("grasp.joints", &self.grasp.joints),
            ("pregrasp.joints", &self.pregrasp.joints),
        ] {
            for (name, v) in crate::world::joints::HAND_JOINTS
                .iter()
                .zip(joints.to_array())
            {
                out.push((format!("{table}.{name}"), v, "rad", std::f64::consts::PI));
            }
        }
        out
    }

    /// Does a closing that sensed `sensed` (order of
    /// [`crate::world::joints::FINGERS`]) hold with every holding finger?
    /// True when none were measured.
    pub fn held_by(&self, sensed: &[bool; 5]) -> bool {
        self.holding.map_or(true, |h| {
            h.iter().zip(sensed).all(|(&need, &has)| !need || has)
        })
    }

    /// Wrist (hand_base) pose in the object frame at the grasp.
    pub fn wrist_pose(&self) -> Isometry3<f64> {
        let [x, y, z] = self.grasp.wrist_pos;
        let [w, i, j, k] = self.grasp.wrist_quat;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
        )
    }

    /// Wrist pose in the object frame at the pre-grasp.
    pub fn pregrasp_wrist_pose(&self) -> Isometry3<f64> {
        let mut p = self.wrist_pose();
        p.translation.vector += Vector3::from(self.pregrasp.wrist_offset);
        p
    }
}

/// One object: where its files are and its parsed grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSpec {
    /// File stem, e.g. "jug".
    pub name: String,
    /// Absolute path of the MJCF fragment.
    pub xml: PathBuf,
    /// Absolute path of the grasp file.
    pub grasp_file: PathBuf,
    pub grasp: GraspSpec,
}

impl ObjectSpec {
    /// A bare name (`jug`) → `objects_dir/jug.xml`; anything that looks like a path
    /// (has a separator or ends in `.xml`) → that file. Unknown names list the
    /// available ones.
    pub fn resolve(name_or_path: &str, objects_dir: &Path) -> Result<ObjectSpec> {
        ObjectSpec::from_xml(&ObjectSpec::xml_path(name_or_path, objects_dir)?)
    }

    /// The MJCF file [`ObjectSpec::resolve`] loads for `name_or_path`.
    pub fn xml_path(name_or_path: &str, objects_dir: &Path) -> Result<PathBuf> {
        let looks_like_path = name_or_path.ends_with(".xml")
            || name_or_path.contains('/')
            || name_or_path.contains(std::path::MAIN_SEPARATOR);
        if looks_like_path {
            return Ok(PathBuf::from(name_or_path));
        }
        let xml = objects_dir.join(format!("{name_or_path}.xml"));
        if !xml.is_file() {
            let names = ObjectSpec::available(objects_dir).unwrap_or_default();
            bail!(
                "unknown object '{name_or_path}' in {}; available: {}",
                objects_dir.display(),
                if names.is_empty() {
                    "(none)".to_string()
                } else {
                    names.join(", ")
                }
            );
        }
        Ok(xml)
    }

    /// Loads `NAME.xml` and the `NAME.grasp.toml` beside it.
    pub fn from_xml(xml: &Path) -> Result<ObjectSpec> {
        let (name, xml) = ObjectSpec::load_mjcf(xml)?;
        let grasp_file = xml.with_file_name(format!("{name}.grasp.toml"));
        let text = std::fs::read_to_string(&grasp_file)
            .with_context(|| format!("grasp file {} cannot be read", grasp_file.display()))?;
        let grasp = GraspSpec::parse(&text, &grasp_file)?;
        Ok(ObjectSpec {
            name,
            xml,
            grasp_file,
            grasp,
        })
    }

    /// Loads `NAME.xml` with `grasp` in place of a grasp file (grasp
    /// synthesis: the file `NAME.grasp.toml` need not exist yet).
    pub fn with_grasp(xml: &Path, grasp: GraspSpec) -> Result<ObjectSpec> {
        let (name, xml) = ObjectSpec::load_mjcf(xml)?;
        let grasp_file = xml.with_file_name(format!("{name}.grasp.toml"));
        Ok(ObjectSpec {
            name,
            xml,
            grasp_file,
            grasp,
        })
    }

    /// The canonical path and stem of an object MJCF, its numbers checked.
    fn load_mjcf(xml: &Path) -> Result<(String, PathBuf)> {
        let xml = xml
            .canonicalize()
            .with_context(|| format!("object file {} not found", xml.display()))?;
        let name = xml
            .file_stem()
            .and_then(|s| s.to_str())
            .context("object file has no name")?
            .to_string();
        let mjcf = std::fs::read_to_string(&xml)
            .with_context(|| format!("object file {} cannot be read", xml.display()))?;
        if let Some(bad) = crate::mujoco::mjcf_numbers::first_bad_number(&mjcf) {
            bail!("object file {}: {bad}", xml.display());
        }
        Ok((name, xml))
    }

    /// Names of the objects in `objects_dir` (every `NAME.xml`), sorted.
    pub fn available(objects_dir: &Path) -> Result<Vec<String>> {
        let mut out = Vec::new();
        for e in std::fs::read_dir(objects_dir)
            .with_context(|| format!("reading {}", objects_dir.display()))?
        {
            let p = e?.path();
            if p.extension().and_then(|x| x.to_str()) == Some("xml") {
                if let Some(s) = p.file_stem().and_then(|s| s.to_str()) {
                    out.push(s.to_string());
                }
            }
        }
        out.sort();
        Ok(out)
    }
}
