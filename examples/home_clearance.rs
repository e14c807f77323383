//! The tallest object the robot's home pose clears at each placement the
//! bench and `object check` use (3 × 3 points of the placement region):
//! a square box of each footprint, standing on the table at the point, grown
//! in 1 cm steps until MuJoCo finds a penetrating robot–object contact with
//! the robot at home. The README's "Your own object" cites the table.
//!
//! `cargo run --release --example home_clearance` (about 20 s; markdown on
//! stdout, committed as `results/home_clearance.md`).

use std::path::Path;

use anyhow::Result;
use nalgebra::Isometry3;
use spamplan::world::{GraspWorld, ObjectSpec};

/// Footprints (m, square side).
const SIDES_M: [f64; 3] = [0.06, 0.10, 0.16];
/// Heights tried (m): 5 cm to 1 m in 1 cm steps.
const STEP_M: f64 = 0.01;
const MAX_M: f64 = 1.0;

/// Does the home pose touch a `side` × `side` × `height` box at each point?
fn touches(dir: &Path, side: f64, height: f64, points: &[(f64, f64)]) -> Result<Vec<bool>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let xml = dir.join("box.xml");
    std::fs::write(
        &xml,
        format!(
            "<mujoco><worldbody><body name=\"object\"><freejoint name=\"object_free\"/>\
             <geom name=\"box\" type=\"box\" size=\"{} {} {}\" pos=\"0 0 {}\" mass=\"0.3\" group=\"2\"/>\
             </body></worldbody></mujoco>",
            side / 2.0,
            side / 2.0,
            height / 2.0,
            height / 2.0
        ),
    )?;
    std::fs::copy(
        root.join("mjcf/objects/stapler.grasp.toml"),
        dir.join("box.grasp.toml"),
    )?;
    let spec = ObjectSpec::from_xml(&xml)?;
    let world = GraspWorld::compose(
        &root.join("mjcf/grasp/robot.xml"),
        &spec,
        &Isometry3::identity(),
    )?;
    let mut data = world.new_data()?;
    points
        .iter()
        .map(|&(x, y)| {
            world.reset(&mut data)?;
            data.set_free_joint_pose(world.object_joint, &Isometry3::translation(x, y, 0.0))?;
            data.forward()?;
            Ok(world
                .robot_object_contacts(&data)?
                .iter()
                .any(|c| c.dist < 0.0))
        })
        .collect()
}

fn main() -> Result<()> {
    let dir = tempfile::tempdir()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let probe = {
        let xml = dir.path().join("probe.xml");
        std::fs::copy(root.join("mjcf/objects/stapler.xml"), &xml)?;
        std::fs::copy(
            root.join("mjcf/objects/stapler.grasp.toml"),
            dir.path().join("probe.grasp.toml"),
        )?;
        GraspWorld::compose(
            &root.join("mjcf/grasp/robot.xml"),
            &ObjectSpec::from_xml(&xml)?,
            &Isometry3::identity(),
        )?
    };
    let r = probe.region;
    let xs = [r.x.0, 0.5 * (r.x.0 + r.x.1), r.x.1];
    let ys = [r.y.0, 0.5 * (r.y.0 + r.y.1), r.y.1];
    let points: Vec<(f64, f64)> = xs
        .iter()
        .flat_map(|&x| ys.iter().map(move |&y| (x, y)))
        .collect();
    // per side, per point: the tallest clear height (m), None if even 5 cm touches
    let mut tallest: Vec<Vec<Option<f64>>> = Vec::new();
    for side in SIDES_M {
        let mut best: Vec<Option<f64>> = vec![None; points.len()];
        let mut open: Vec<bool> = vec![true; points.len()];
        let mut h = 0.05;
        while h <= MAX_M + 1e-9 && open.iter().any(|&o| o) {
            let t = touches(dir.path(), side, h, &points)?;
            for k in 0..points.len() {
                if open[k] {
                    if t[k] {
                        open[k] = false;
                    } else {
                        best[k] = Some(h);
                    }
                }
            }
            h += STEP_M;
        }
        tallest.push(best);
    }
    println!("# The tallest object the home pose clears\n");
    println!(
        "`cargo run --release --example home_clearance`: a square box of each footprint on the table at each of the 3 × 3 placement points (the region x {:+.2}…{:+.2} m, y {:+.2}…{:+.2} m, world frame; the robot stands at x = −0.6 m, y = 0), grown in {:.0} cm steps until MuJoCo finds a penetrating contact with the robot at its home pose. Heights in cm; \"≥ {:.0}\" = clear up to the largest height tried.\n",
        r.x.0,
        r.x.1,
        r.y.0,
        r.y.1,
        STEP_M * 100.0,
        MAX_M * 100.0
    );
    let head: Vec<String> = SIDES_M
        .iter()
        .map(|s| format!("{:.0} × {:.0} cm", s * 100.0, s * 100.0))
        .collect();
    println!("| placement x, y (m) | {} |", head.join(" | "));
    println!("|---|{}", "---|".repeat(SIDES_M.len()));
    for (k, (x, y)) in points.iter().enumerate() {
        let cells: Vec<String> = tallest
            .iter()
            .map(|b| match b[k] {
                None => "< 5".to_string(),
                Some(h) if h + STEP_M > MAX_M + 1e-9 => format!("≥ {:.0}", MAX_M * 100.0),
                Some(h) => format!("{:.0}", h * 100.0),
            })
            .collect();
        println!("| {x:+.2}, {y:+.2} | {} |", cells.join(" | "));
    }
    Ok(())
}
