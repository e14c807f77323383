//! The execution tracker (push::tracking): the plan's push carried along with
//! the object, and SELECT_ACTION from the observed state towards a node.

use std::path::Path;

use spamplan::push::rrt::settled_state;
use spamplan::push::simulate::{simulate_push, AimedPush, StopRule};
use spamplan::push::tracking::{relative_push, track, PlannedPush};
use spamplan::push::trial::{parse_pose, Robot, Setup};
use spamplan::push::{sample_random_actions, PushParams};

fn setup() -> Setup {
    Setup::load(
        Robot::Finger,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf"),
    )
    .unwrap()
}

#[test]
fn a_carried_push_meets_the_moved_object_at_the_same_points() {
    let s = setup();
    let (w, pusher, params) = (&s.world, s.pusher.as_ref(), PushParams::default());
    let (sa, a) = settled_state(w, pusher, &parse_pose("0.0,0.0,0", w).unwrap(), &params).unwrap();
    let (sb, b) =
        settled_state(w, pusher, &parse_pose("0.03,-0.02,20", w).unwrap(), &params).unwrap();
    let pushes = sample_random_actions(w, pusher, &sa, 8, &params, 3).unwrap();
    assert!(pushes.len() >= 4, "only {} candidates", pushes.len());
    let t = b * a.inverse();
    let mut carried = 0;
    for p in &pushes {
        let Some(c) = relative_push(w, pusher, &sb, p, &a, &b, &params).unwrap() else {
            continue;
        };
        carried += 1;
        for (moved, orig) in [
            (c.start, p.start),
            (c.end, p.end),
            (c.entry.point, p.entry.point),
        ] {
            let expected = t.transform_point(&orig.into()).coords;
            assert!((moved - expected).norm() < 1e-9, "{moved} vs {expected}");
        }
        assert_eq!(c.entry.face, p.entry.face);
    }
    assert!(
        carried >= 2,
        "only {carried} of {} pushes carried over",
        pushes.len()
    );
}

#[test]
fn tracking_takes_the_plans_push_at_its_node_and_corrects_elsewhere() {
    let s = setup();
    let (w, pusher, params) = (&s.world, s.pusher.as_ref(), PushParams::default());
    let (sa, a) = settled_state(w, pusher, &parse_pose("0.0,0.0,0", w).unwrap(), &params).unwrap();
    let pushes = sample_random_actions(w, pusher, &sa, 8, &params, 5).unwrap();
    // A "plan" of one push: where the first push that moves the object leaves it.
    let (push, node) = pushes
        .iter()
        .find_map(|p| {
            let out = w
                .with_data(|d| {
                    let aimed = AimedPush {
                        push: p,
                        x_rand: &a,
                        stop: StopRule::After(12),
                    };
                    simulate_push(w, pusher, d, &sa, &aimed, &params)
                })
                .unwrap();
            out.is_candidate().then(|| (p.clone(), out))
        })
        .expect("some push moves the object");
    let planned = PlannedPush {
        push: &push,
        checkpoints: node.checkpoints,
        parent: a,
    };
    // At the node it was planned from: the plan's push, nothing simulated.
    let at_node = track(w, pusher, &sa, &node.pose, Some(planned), &params, 1)
        .unwrap()
        .unwrap();
    assert!(at_node.planned && at_node.candidates == 0);
    assert_eq!(at_node.push, push);
    // From 2 cm / 10° away: a push predicted (in the model) nearer the node than the object is.
    let (sb, b) =
        settled_state(w, pusher, &parse_pose("0.02,0.0,10", w).unwrap(), &params).unwrap();
    let metric = w.metric();
    let off = track(w, pusher, &sb, &node.pose, Some(planned), &params, 1)
        .unwrap()
        .unwrap();
    assert!(off.candidates >= 2, "own pushes and N candidates compete");
    assert!(off.rho < metric.rho(&node.pose, &b));
    // The prediction is what the model does with that push from there.
    let replay = w
        .with_data(|d| {
            let aimed = AimedPush {
                push: &off.push,
                x_rand: &node.pose,
                stop: StopRule::After(off.checkpoints),
            };
            simulate_push(w, pusher, d, &sb, &aimed, &params)
        })
        .unwrap();
    assert!((replay.pose.translation.vector - off.predicted.translation.vector).norm() < 1e-9);
}
