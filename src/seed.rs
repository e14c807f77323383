//! Seed derivation: every random draw comes from a ChaCha8
//! stream named by its place in the algorithm (seed, RRT iteration, local
//! iteration, candidate), so results never depend on thread scheduling.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// SplitMix64 finaliser: a bijective 64-bit mix.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A seed for the stream at `path` under `seed`.
pub fn derive_seed(seed: u64, path: &[u64]) -> u64 {
    path.iter().fold(mix(seed), |h, &p| mix(h ^ mix(p)))
}

/// The ChaCha8 generator of the stream at `path` under `seed`.
pub fn derive_rng(seed: u64, path: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive_seed(seed, path))
}

/// The named random streams: the first element of a [`derive_seed`] path,
/// one per random source. The values are part of the benchmark's identity
/// (changing one changes every row drawn from it).
pub mod stream {
    /// Push RRT: the sampler of x_rand (Alg. 1).
    pub const RRT_SAMPLER: u64 = 0;
    /// Push RRT: iteration k's local planner (Alg. 2), `[RRT_ITERATION, k]`.
    pub const RRT_ITERATION: u64 = 1;
    /// Push execution: the tracker before executed push k, `[EXEC_TRACK, k]`.
    pub const EXEC_TRACK: u64 = 2;
    /// Push execution: goal correction j after path k, `[EXEC_CORRECT, k, j, attempt]`.
    pub const EXEC_CORRECT: u64 = 3;
    /// Warm push re-plan: the junction check of iteration k's π step s,
    /// `[RRT_JUNCTION, k, s]` (`push::rrt::Graft`).
    pub const RRT_JUNCTION: u64 = 4;
    /// Push bench: the random start/goal pair of task t, `[PUSH_TASK, t]`.
    pub const PUSH_TASK: u64 = 10;
    /// Push bench: configuration c on task t, `[PUSH_TRIAL, c, t]`.
    pub const PUSH_TRIAL: u64 = 11;
    /// Push task sampling: resting start and goal poses in the workspace.
    pub const PUSH_TASK_POSES: u64 = 0x7a5c;
    /// Grasp bench: trial of an object with a view count, `[GRASP_TRIAL, fnv1a(object), views, trial]`.
    pub const GRASP_TRIAL: u64 = 30;
    /// Grasp bench: an object's model cloud and surflet table, `[GRASP_OBJECT_MODEL, fnv1a(object)]`.
    pub const GRASP_OBJECT_MODEL: u64 = 31;
    /// Grasp synthesis: its placements and perturbations.
    pub const GRASP_SYNTHESIS: u64 = 32;
    /// Grasp: the true-pose placements of the holding-finger measurement, `[GRASP_HOLDING, k]`.
    pub const GRASP_HOLDING: u64 = 33;
    /// Grasp episode: the belief poses a probing closing is predicted under.
    pub const GRASP_PROBE: u64 = 34;
    /// Grasp episode: estimates and planning hypotheses of one strategy run.
    pub const GRASP_EPISODE: u64 = 0x6e_7261_7370;
    /// Grasp scenario: placement and query views, as `seed ^ SCENARIO_VIEWS`.
    pub const SCENARIO_VIEWS: u64 = 0x5ce7_a210;
    /// Grasp scenario: the surflet fitting of the query, as `seed + SCENARIO_FITTING`.
    pub const SCENARIO_FITTING: u64 = 1;
    /// Grasp scenario: the trial's calibration error, then the belief's spread by its distribution.
    pub const CALIBRATION: u64 = 0xca1b;
}

/// FNV-1a (64 bit) of `bytes`: a stable hash for names in seeds and for file
/// contents in a run's identity.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}
