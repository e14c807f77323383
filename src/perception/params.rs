//! Every tunable of the perception pipeline, with its default, unit and reason,
//! in one place (house style: no magic numbers in the algorithms).

use crate::perception::sensor::SensorModel;

/// Virtual depth camera (§6.2, §7.4.2: an Asus Xtion / Kinect-class sensor).
#[derive(Debug, Clone, PartialEq)]
pub struct CameraParams {
    /// Image width (pixels). Default 200: at the views' 1 m with a 45° vertical
    /// field of view this gives ~5.5 mm between samples, close to the 5 mm
    /// voxel, so a downsampled view keeps about one point per voxel (a Kinect's
    /// 640×480 is denser, but the voxel grid throws that density away; the
    /// sensor's lateral noise is in the native pixels all the same).
    pub width: usize,
    /// Image height (pixels). Default 150 (4:3 like the Kinect).
    pub height: usize,
    /// Vertical field of view (degrees). Default 45°, the Kinect/Xtion's ~43–45°.
    pub fovy_deg: f64,
    /// The depth sensor: working range, noise, quantisation, grazing cut-off,
    /// flying pixels. Default the Kinect v1 model of
    /// [`crate::perception::sensor`] (Nguyen et al. 2012, Khoshelham &
    /// Elberink 2012); [`SensorModel::ideal`] returns exact depths.
    pub sensor: SensorModel,
    /// MuJoCo geom groups the rays can hit (`mj_ray`'s `geomgroup`: 1 = seen).
    /// Default None = every group. The grasp pipeline sets it so the robot's
    /// group is transparent: a robot in its home pose is stretched over the
    /// table and would otherwise occlude the object from the top views.
    pub geom_groups: Option<[u8; 6]>,
}

impl Default for CameraParams {
    fn default() -> Self {
        CameraParams {
            width: 200,
            height: 150,
            fovy_deg: 45.0,
            sensor: SensorModel::default(),
            geom_groups: None,
        }
    }
}

/// The fixed viewpoints around an object (§7.4.2: the model is 7 merged views,
/// 5 for the coke bottle). Views are ordered: `n_around` views at azimuths
/// 0, 360/n, … degrees (about world z, azimuth 0 = camera on the object's +x
/// side) at `elevation_deg`, then, if `top`, one view from straight above.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewLayout {
    /// Views on the ring around the object. Default 6 (60° spacing).
    pub n_around: usize,
    /// Elevation of the ring views above the object's horizontal plane (degrees).
    /// Default 40°: a robot-mounted camera looking down onto a table.
    pub elevation_deg: f64,
    /// Camera distance from the look-at point (m). Default 1.0 m: inside the
    /// Kinect's 0.8–3.5 m working range with room for the object's own depth
    /// and the calibration error, a table-top setting as in the thesis.
    pub distance: f64,
    /// Whether to add the view from above. Default true (6 + 1 = 7 views).
    pub top: bool,
}

impl Default for ViewLayout {
    fn default() -> Self {
        ViewLayout {
            n_around: 6,
            elevation_deg: 40.0,
            distance: 1.0,
            top: true,
        }
    }
}

impl ViewLayout {
    /// The coke bottle's 5-view layout (§7.4.2): 4 around at 90° + 1 from above.
    pub fn five_views() -> ViewLayout {
        ViewLayout {
            n_around: 4,
            ..ViewLayout::default()
        }
    }
}

/// Point-cloud processing.
#[derive(Debug, Clone, PartialEq)]
pub struct CloudParams {
    /// Voxel edge for downsampling (m). Default 5 mm: about the camera's sample
    /// spacing at the views' 1 m and well below the fingertip-scale features that matter
    /// for grasping.
    pub voxel: f64,
    /// Neighbours for PCA normals. Default 20 (a ~2.5 cm patch at 5.5 mm
    /// spacing): with 2 mm depth noise, 12 neighbours gave ~10° median normal
    /// error on a flat face, 20 give ~6° (tests/perception.rs).
    pub normal_k: usize,
    /// Neighbours farther than this are ignored for normals (m), so patches do
    /// not straddle depth discontinuities. Default 2.5 cm.
    pub normal_radius: f64,
    /// A model point is "covered" if a query point lies within this radius (m).
    /// Default 5 mm = one voxel. At 1 cm (2 voxels) coverage saturated: in the
    /// grasp world 3 random views of the jug already covered 96 % of its model
    /// and 5 views 97 %, because a point on the outside of a 3 mm wall also
    /// "covers" the unseen inside. One voxel spreads the thesis's coverage axis
    /// (jug: ~40 / 75 / 91 / 97 % for 1 / 3 / 5 / 7 views with the sensor model,
    /// examples/perception_accept.rs).
    pub coverage_radius: f64,
}

impl Default for CloudParams {
    fn default() -> Self {
        CloudParams {
            voxel: 0.005,
            normal_k: 20,
            normal_radius: 0.025,
            coverage_radius: 0.005,
        }
    }
}

/// Surflet-pair model fitting (§6.3.2, after Hillenbrand & Fuchs 2011; features
/// as in Drost et al. 2010).
#[derive(Debug, Clone, PartialEq)]
pub struct FittingParams {
    /// Model surflet pairs sampled into the hash table. Default 200 000.
    pub model_pairs: usize,
    /// Pairs closer than this are skipped (m): their direction `d` is dominated
    /// by noise. Default 1.5 cm.
    pub min_pair_dist: f64,
    /// Pairs farther apart are skipped (m): such pairs rarely survive partial
    /// views. Default 20 cm (about the diameter of the thesis's objects).
    pub max_pair_dist: f64,
    /// Distance bin of the feature ‖d‖ (m). Default 1 cm.
    pub dist_bin: f64,
    /// Angle bin of the three feature angles (degrees). Default 12° (15 bins
    /// over 180°), coarse enough for PCA normals on noisy data.
    pub angle_bin_deg: f64,
    /// Fresh query pairs per particle. Default 120.
    pub query_pairs: usize,
    /// Model pairs drawn from a matching bin per query pair. Default 4.
    pub matches_per_pair: usize,
    /// Mean-shift starts per particle (votes drawn at random). Default 12.
    pub ms_starts: usize,
    /// Mean-shift iterations cap. Default 12.
    pub ms_iters: usize,
    /// Mean-shift Gaussian bandwidth on position (m). Default 1 cm.
    pub ms_bandwidth_pos: f64,
    /// Mean-shift Gaussian bandwidth on rotation angle (degrees). Default 10°.
    pub ms_bandwidth_rot_deg: f64,
    /// Query points used to score particles (fixed per belief so weights are
    /// comparable). Default 250.
    pub weight_points: usize,
    /// σ of the importance weight `exp(−mean d²/σ²)` (m). Default 2 mm (the
    /// sensor's axial noise at the views' 1 m, 1.9 mm): a correct pose has mean d² ≈ σ², one that misplaces a jug's
    /// handle (~10% of points at the truncation) is ~e⁻⁵ lighter. 4 mm left the
    /// 7-view belief spread at ~50° because wrong poses were barely penalised.
    pub weight_sigma: f64,
    /// Nearest-neighbour distances are truncated here (m) so one outlier does
    /// not zero a weight. Default 1.5 cm.
    pub weight_trunc: f64,
    /// Particles in a belief. Default 500 (the thesis uses "thousands"; 500
    /// keeps a belief within ~2 s on 2 cores).
    pub particles: usize,
}

impl Default for FittingParams {
    fn default() -> Self {
        FittingParams {
            model_pairs: 200_000,
            min_pair_dist: 0.015,
            max_pair_dist: 0.20,
            dist_bin: 0.01,
            angle_bin_deg: 12.0,
            query_pairs: 120,
            matches_per_pair: 4,
            ms_starts: 12,
            ms_iters: 12,
            ms_bandwidth_pos: 0.01,
            ms_bandwidth_rot_deg: 10.0,
            weight_points: 250,
            weight_sigma: 0.002,
            weight_trunc: 0.015,
            particles: 500,
        }
    }
}

/// Estimating one pose from a belief (§6.3.2 mean-shift, §7.3.1 clustering).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimateParams {
    /// Gaussian bandwidth on position (m). Default 1.5 cm.
    pub bandwidth_pos: f64,
    /// Gaussian bandwidth on rotation angle (degrees). Default 12°.
    pub bandwidth_rot_deg: f64,
    /// Mean-shift iteration cap. Default 30.
    pub iters: usize,
    /// Mean-shift starts (the heaviest particles). Default 64.
    pub starts: usize,
    /// Modes closer than this in position (m) and in rotation (below) merge into
    /// one cluster (§7.3.1 "agglomerates the most similar clusters").
    /// Default 2 cm.
    pub merge_pos: f64,
    /// Rotation threshold for merging modes (degrees). Default 15°.
    pub merge_rot_deg: f64,
}

impl Default for EstimateParams {
    fn default() -> Self {
        EstimateParams {
            bandwidth_pos: 0.015,
            bandwidth_rot_deg: 12.0,
            iters: 30,
            starts: 64,
            merge_pos: 0.02,
            merge_rot_deg: 15.0,
        }
    }
}

use crate::perception::calibration::Calibration;

/// All perception tunables.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PerceptionParams {
    pub camera: CameraParams,
    pub layout: ViewLayout,
    pub cloud: CloudParams,
    pub fitting: FittingParams,
    pub estimate: EstimateParams,
    /// The camera-to-robot calibration error's distribution (exact by default).
    pub calibration: Calibration,
}
