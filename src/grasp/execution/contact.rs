//! Contact detection from the 15 hand joint torques (thesis §7.3.4, Alg. 5).
//!
//! The DLR/HIT Hand II has no tactile skin: a contact shows up as a change of
//! the joint torques that the finger's own motion does not explain. Alg. 5
//! filters each joint's last `window` torque readings with a Gaussian-derivative
//! low-pass filter,
//!
//! ```text
//! x    ← [−mask_size : 1 : mask_size]      (MATLAB colon: step 1)
//! mask ← diff(normpdf(x, 0, σ))
//! L    ← conv(data, mask)
//! ```
//!
//! with mask_size = 2, σ = 1, window = 40 readings, and reports a contact when
//! the response exceeds a threshold (0.05 on Boris, in that hand's units).
//!
//! **Sampling of −2..2.** `x = −2:1:2` in MATLAB is the 5 points −2, −1, 0, 1, 2
//! (step 1 is the colon default the pseudo-code spells out), so the mask has
//! 4 taps, ≈ [0.1880, 0.1570, −0.1570, −0.1880]. Its taps sum to 0 (the pdf is
//! symmetric), so a constant torque — gravity, a steady servo load — gives a zero
//! response; a torque ramp of `s` N·m per reading gives ≈ +0.72·s (a
//! smoothed derivative, in N·m per reading). Contacts can push a joint either
//! way, so the detector compares |response| with the threshold.
//!
//! **Which part of `conv`.** MATLAB's `conv(data, mask)` is the *full*
//! convolution (length 40 + 4 − 1); its first and last 3 outputs see the zero
//! padding, i.e. a step from 0 to the current torque level, which would fire on
//! any loaded joint. The detector therefore only uses the *valid* outputs (the
//! mask fully inside the window). Evaluated every control step, the newest
//! valid output is the only new one, so testing it each step is the same as
//! testing the whole window once per step; [`ContactDetector::filtered`] gives
//! the window's valid outputs for plots. [`lowpass_filter`] is the literal Alg. 5.
//!
//! **Threshold in MuJoCo units (N·m).** Calibrated by `examples/contact_calibrate.rs`
//! on recorded free-motion trajectories (the same reach/close trajectories with
//! the object removed, `tests/common/contact_record.rs`): the threshold is 1.5 × the
//! largest |response| of any joint over all free-motion readings (larger than
//! its 99.9th percentile, see [`DetectorParams::default`] for the numbers).
//!
//! MuJoCo's contact list is never read here; it is the ground truth that the
//! tests and the calibration compare detections against.

use std::collections::VecDeque;

use crate::belief::observation::Touched;
use crate::world::joints::{FINGERS, HAND_JOINTS, NUM_HAND};

/// Tunables of the detector (Alg. 5; defaults = thesis values except the threshold).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectorParams {
    /// mask_size: the mask samples x = −mask_size..=mask_size in steps of 1.
    pub mask_size: usize,
    /// σ of the Gaussian (in readings, as x is in readings).
    pub sigma: f64,
    /// Readings kept per joint (thesis: 40).
    pub window: usize,
    /// |filtered response| above which a joint is in contact (N·m per reading scale).
    /// Thesis: 0.05 in the real hand's units; ours is calibrated, see the module docs.
    pub threshold: f64,
    /// Time between readings (s) = the control step (MuJoCo timestep 2 ms).
    pub dt: f64,
}

impl Default for DetectorParams {
    /// Threshold calibrated with `examples/contact_calibrate.rs 40 1`: 152
    /// contact-free free-motion recordings (4 objects × 40 seeded trials, 8
    /// skipped, 700 readings × 15 joints each): |response| 99th percentile
    /// 1.49e-3, 99.9th 1.83e-3, maximum 1.98e-3 N·m (the thumb's flexion
    /// joints while closing: servo lag = damping × speed changes with the
    /// smoothstep's acceleration; on the approach the maximum is ~1e-4).
    /// Threshold = 1.5 × the maximum ≈ 0.003 (a 50 % margin over anything the
    /// robot's own motion produced; the thesis's 0.05 on Boris is in that
    /// hand's current-based units). Contacts give 0.005–0.05.
    ///
    /// Scored against MuJoCo contacts (latency window 50 ms, the motion
    /// stopping at the first detection): calibration set (seed 1, 304
    /// recordings) precision 0.975, recall 0.937; held-out set
    /// (`contact_calibrate 40 7 0.003`, 312 recordings) precision 0.987,
    /// recall 0.962, latency mean 4.5 ms, max 42 ms; no detection in any
    /// contact-free free-motion run. Misses: palm-first contacts (no finger
    /// joint sees them) and slow thumb contacts inside the jug at the end of
    /// the approach. With torque noise the threshold must grow: σ = 2 mN·m
    /// ⇒ threshold 0.0063, recall 0.66 (`NOISE=0.002`).
    fn default() -> Self {
        DetectorParams {
            mask_size: 2,
            sigma: 1.0,
            window: 40,
            threshold: DEFAULT_THRESHOLD,
            dt: 0.002,
        }
    }
}

/// Calibrated threshold (N·m, filter-response units), see [`DetectorParams::default`].
pub const DEFAULT_THRESHOLD: f64 = 0.003;

/// `diff(normpdf(−m:1:m, 0, σ))`: 2m taps.
pub fn gaussian_derivative_mask(mask_size: usize, sigma: f64) -> Vec<f64> {
    let m = mask_size as i64;
    let pdf: Vec<f64> = (-m..=m)
        .map(|x| {
            let x = x as f64;
            (-0.5 * (x / sigma).powi(2)).exp() / (sigma * (2.0 * std::f64::consts::PI).sqrt())
        })
        .collect();
    pdf.windows(2).map(|w| w[1] - w[0]).collect()
}

/// Alg. 5 literally: MATLAB's full `conv(data, mask)`, length `n + m − 1`.
pub fn lowpass_filter(data: &[f64], mask: &[f64]) -> Vec<f64> {
    if data.is_empty() || mask.is_empty() {
        return Vec::new();
    }
    let n = data.len() + mask.len() - 1;
    (0..n)
        .map(|i| {
            mask.iter()
                .enumerate()
                .filter(|&(k, _)| i >= k && i - k < data.len())
                .map(|(k, &m)| m * data[i - k])
                .sum()
        })
        .collect()
}

/// The valid part of `conv(data, mask)` (mask fully inside `data`): outputs
/// `m−1 ..= n−1` of [`lowpass_filter`].
pub fn filter_valid(data: &[f64], mask: &[f64]) -> Vec<f64> {
    if data.len() < mask.len() || mask.is_empty() {
        return Vec::new();
    }
    let full = lowpass_filter(data, mask);
    full[mask.len() - 1..data.len()].to_vec()
}

/// One detected contact: the reading at which the filtered torque of at least
/// one joint first exceeded the threshold since the last reset.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Index of the reading since the last reset (0-based).
    pub step: usize,
    /// `step · dt` (s since the last reset).
    pub time: f64,
    /// Joints over the threshold, indices into [`HAND_JOINTS`].
    pub joints: Vec<usize>,
    /// Fingers owning those joints, order of [`FINGERS`].
    pub fingers: [bool; 5],
    /// The filtered response of every joint at this reading.
    pub response: [f64; NUM_HAND],
}

impl Detection {
    pub fn joint_names(&self) -> Vec<&'static str> {
        self.joints.iter().map(|&j| HAND_JOINTS[j]).collect()
    }

    pub fn finger_names(&self) -> Vec<&'static str> {
        (0..5)
            .filter(|&f| self.fingers[f])
            .map(|f| FINGERS[f])
            .collect()
    }
}

/// Streaming Alg. 5 over the 15 hand joints. Latches the first detection: the
/// caller stops the motion on it, handles the contact and calls [`reset`](Self::reset)
/// before the next trajectory.
#[derive(Debug, Clone)]
pub struct ContactDetector {
    params: DetectorParams,
    mask: Vec<f64>,
    window: Vec<VecDeque<f64>>,
    step: usize,
    latched: Option<Detection>,
}

impl ContactDetector {
    pub fn new(params: DetectorParams) -> Self {
        ContactDetector {
            mask: gaussian_derivative_mask(params.mask_size, params.sigma),
            window: vec![VecDeque::with_capacity(params.window + 1); NUM_HAND],
            params,
            step: 0,
            latched: None,
        }
    }

    pub fn params(&self) -> &DetectorParams {
        &self.params
    }

    pub fn mask(&self) -> &[f64] {
        &self.mask
    }

    /// Forgets the readings and the latched detection.
    pub fn reset(&mut self) {
        for w in &mut self.window {
            w.clear();
        }
        self.step = 0;
        self.latched = None;
    }

    /// The latched detection, if any.
    pub fn detection(&self) -> Option<&Detection> {
        self.latched.as_ref()
    }

    /// Readings pushed since the last reset.
    pub fn steps(&self) -> usize {
        self.step
    }

    /// Newest valid filter output of every joint (0 until the window holds a mask's length).
    pub fn response(&self) -> [f64; NUM_HAND] {
        let m = self.mask.len();
        std::array::from_fn(|j| {
            let w = &self.window[j];
            if w.len() < m {
                return 0.0;
            }
            // conv: y[n] = Σ_k mask[k]·data[n−k], n = newest
            let n = w.len() - 1;
            self.mask
                .iter()
                .enumerate()
                .map(|(k, &c)| c * w[n - k])
                .sum()
        })
    }

    /// Valid filter outputs over the current window of joint `j` (oldest first).
    pub fn filtered(&self, j: usize) -> Vec<f64> {
        let data: Vec<f64> = self.window[j].iter().copied().collect();
        filter_valid(&data, &self.mask)
    }

    /// Adds one reading of the 15 torques (N·m, order of [`HAND_JOINTS`]).
    /// Returns the detection on the reading that first crosses the threshold,
    /// `None` before and after it (see [`detection`](Self::detection)).
    pub fn push(&mut self, torques: &[f64; NUM_HAND]) -> Option<Detection> {
        for (w, &t) in self.window.iter_mut().zip(torques) {
            w.push_back(t);
            if w.len() > self.params.window {
                w.pop_front();
            }
        }
        let step = self.step;
        self.step += 1;
        if self.latched.is_some() {
            return None;
        }
        let response = self.response();
        let joints: Vec<usize> = (0..NUM_HAND)
            .filter(|&j| response[j].abs() > self.params.threshold)
            .collect();
        if joints.is_empty() {
            return None;
        }
        let mut fingers = [false; 5];
        for &j in &joints {
            fingers[j / 3] = true;
        }
        let d = Detection {
            step,
            time: step as f64 * self.params.dt,
            joints,
            fingers,
            response,
        };
        self.latched = Some(d.clone());
        Some(d)
    }
}

/// Real-loop classification of a detection (no ground truth): the only
/// environment in the grasp world is the table plane z = `table_z`, so a
/// detected finger whose fingertip site height `tip_z` (m, world; from
/// `GraspWorld::fingertip_poses`) is within `margin` (m; e.g. 15 mm = the
/// 9 mm link radius + slack) of the table touched the table; every other
/// detected finger touched the object. The detection is [`Touched::Object`] if at least
/// one detected finger is classified as touching the object — those fingers
/// are the y_j = 1 readings of the update.
pub fn classify_detection(
    detection: &Detection,
    tip_z: &[f64; 5],
    table_z: f64,
    margin: f64,
) -> ([bool; 5], Touched) {
    let mut object = [false; 5];
    for f in 0..5 {
        object[f] = detection.fingers[f] && tip_z[f] > table_z + margin;
    }
    let touched = if object.iter().any(|&o| o) {
        Touched::Object
    } else {
        Touched::Environment
    };
    (object, touched)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mask_is_antisymmetric_and_sums_to_zero() {
        let m = gaussian_derivative_mask(2, 1.0);
        assert_eq!(m.len(), 4);
        assert!((m[0] - 0.187_98).abs() < 1e-4 && (m[1] - 0.156_97).abs() < 1e-4);
        assert!((m[0] + m[3]).abs() < 1e-12 && (m[1] + m[2]).abs() < 1e-12);
        assert!(m.iter().sum::<f64>().abs() < 1e-12);
    }

    #[test]
    fn streaming_response_is_the_last_valid_output() {
        let mut d = ContactDetector::new(DetectorParams {
            threshold: 1e9,
            ..Default::default()
        });
        let data: Vec<f64> = (0..50).map(|i| (i as f64 * 0.3).sin()).collect();
        for &x in &data {
            d.push(&[x; NUM_HAND]);
        }
        let v = filter_valid(&data[10..], d.mask());
        assert!((d.response()[7] - v.last().unwrap()).abs() < 1e-12);
        assert_eq!(d.filtered(0), v);
        assert_eq!(lowpass_filter(&data[10..], d.mask()).len(), 43);
    }

    #[test]
    fn constant_torque_never_fires_ramp_fires_once() {
        let mut d = ContactDetector::new(DetectorParams::default());
        for _ in 0..100 {
            assert!(d.push(&[0.7; NUM_HAND]).is_none());
        }
        let mut t = [0.7; NUM_HAND];
        let mut hits = 0;
        for k in 0..20 {
            t[4] = 0.7 + 0.05 * k as f64;
            if let Some(det) = d.push(&t) {
                hits += 1;
                assert_eq!(det.joints, vec![4]);
                assert_eq!(det.fingers, [false, true, false, false, false]);
            }
        }
        assert_eq!(hits, 1);
        d.reset();
        assert!(d.detection().is_none() && d.steps() == 0);
    }
}
