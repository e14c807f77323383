//! The hierarchical PRM's levels (§6.4.3): the arm roadmap, the full roadmap
//! around its path, then smoothing.

use super::*;

/// Level 1's approach edges: each kept approach start with the dense cost of
/// its fixed edge into the goal.
type ApproachEdges = Vec<(Vec<f64>, f64)>;

impl<V: ValidityChecker, K: RobotFeatures> Planner<'_, V, K> {
    /// The three levels of the hierarchical PRM (§6.4.3): an arm roadmap
    /// (level 1), a full roadmap around its path (level 2), then shortcut
    /// smoothing; the status and the waypoints start → goal.
    pub(super) fn solve(
        &mut self,
        start: &[f64],
        goal: &[f64],
        approaches: &[Vec<f64>],
        rng: &mut ChaCha8Rng,
    ) -> (PrmStatus, Vec<Vec<f64>>) {
        let dim = self.dim();
        let closed = !approaches.is_empty();
        let l1 = match self.level1(start, goal, approaches, rng) {
            Ok(l1) => l1,
            Err(status) => return (status, Vec::new()),
        };
        let Level1 {
            mut rm,
            path: mut chosen,
            exact,
            n_arm,
            ..
        } = l1;
        if exact && n_arm < dim {
            if let Some((full, p2)) = self.level2(&rm, &chosen, &l1.approach_edges, l1.n_fixed, rng)
            {
                chosen = p2;
                rm = full;
            }
        }
        let mut waypoints: Vec<Node> = chosen.iter().map(|&i| rm.nodes[i].clone()).collect();
        // 3. cost-aware shortcut smoothing, checked densely; the approach edge
        // into the goal is kept as it is
        let last = if closed && exact {
            waypoints.pop()
        } else {
            None
        };
        self.smooth(&mut waypoints, rng);
        waypoints.extend(last);
        let status = if exact {
            PrmStatus::Exact
        } else {
            PrmStatus::Approximate
        };
        (status, waypoints.into_iter().map(|n| n.q).collect())
    }
    /// Level 1: the arm roadmap, hand joints interpolated start → goal; nodes
    /// 0 = start, 1 = goal, 2.. = approaches (fixed, densely priced edges to
    /// 1), grown while unsolved; its best path.
    pub(super) fn level1(
        &mut self,
        start: &[f64],
        goal: &[f64],
        approaches: &[Vec<f64>],
        rng: &mut ChaCha8Rng,
    ) -> Result<Level1, PrmStatus> {
        let dim = self.dim();
        let n_arm = if self.params.n_arm == 0 || self.params.n_arm >= dim {
            dim
        } else {
            self.params.n_arm
        };
        let closed = !approaches.is_empty();
        let (mut rm, approach_edges) = self.fixed_nodes(start, goal, approaches)?;
        let n_fixed = rm.nodes.len();
        let approach_qs: Vec<Vec<f64>> = approach_edges.iter().map(|(q, _)| q.clone()).collect();
        let ends = Ends {
            start,
            goal,
            approaches: &approach_qs,
        };
        self.sample_arm_nodes(&mut rm, &ends, n_arm, rng);
        self.stats.nodes += rm.nodes.len() - 2;
        rm.adj = vec![Vec::new(); rm.nodes.len()];
        fix_approach_edges(&mut rm, &approach_edges);
        self.connect(&mut rm, n_arm, closed, 0);
        let (path, exact) = self.search_growing(&mut rm, &ends, n_arm, closed, rng);
        self.stats.arm_path_nodes = path.len();
        if path.len() < 2 {
            return Err(PrmStatus::NoPath);
        }
        Ok(Level1 {
            rm,
            path,
            exact,
            n_arm,
            n_fixed,
            approach_edges,
        })
    }
    /// Level 1's fixed nodes: 0 = start, 1 = goal, 2.. = the approaches whose
    /// densely priced edge into the goal is finite, with that cost.
    fn fixed_nodes(
        &mut self,
        start: &[f64],
        goal: &[f64],
        approaches: &[Vec<f64>],
    ) -> Result<(Roadmap, ApproachEdges), PrmStatus> {
        let closed = !approaches.is_empty();
        let (Some(s), Some(g)) = (
            self.make_node(start.to_vec()),
            self.make_node(goal.to_vec()),
        ) else {
            return Err(PrmStatus::InvalidStart);
        };
        let mut rm = Roadmap {
            nodes: vec![s, g],
            adj: vec![Vec::new(); 2],
            edge_ok: HashMap::new(),
            fixed_cost: HashMap::new(),
        };
        let mut approach_edges: Vec<(Vec<f64>, f64)> = Vec::new();
        for a in approaches {
            let w = self.dense_edge_cost(a, goal);
            if let (true, Some(n)) = (w.is_finite(), self.make_node(a.clone())) {
                rm.nodes.push(n);
                approach_edges.push((a.clone(), w));
            }
        }
        if closed && approach_edges.is_empty() {
            return Err(PrmStatus::InvalidGoal);
        }
        Ok((rm, approach_edges))
    }
    /// A* on `rm`; while unsolved, grows the roadmap by another batch and
    /// searches again, up to `expansions` times. The last search's path and
    /// whether it is exact.
    fn search_growing(
        &mut self,
        rm: &mut Roadmap,
        ends: &Ends,
        n_arm: usize,
        closed: bool,
        rng: &mut ChaCha8Rng,
    ) -> (Vec<usize>, bool) {
        let (mut path, mut exact) = self.astar(rm);
        for _ in 0..self.params.expansions {
            if exact {
                break;
            }
            let from = rm.nodes.len();
            self.sample_arm_nodes(rm, ends, n_arm, rng);
            self.stats.nodes += rm.nodes.len() - from;
            rm.adj.resize(rm.nodes.len(), Vec::new());
            self.connect(rm, n_arm, closed, from);
            (path, exact) = self.astar(rm);
        }
        (path, exact)
    }
    /// Level 2: the full roadmap around the arm path `chosen` of `rm`: start
    /// = 0, goal = 1, every approach (so level 2 may still switch approach),
    /// the interior of the arm path, then Gaussian samples along it. The
    /// roadmap and its path when that path is exact.
    pub(super) fn level2(
        &mut self,
        rm: &Roadmap,
        chosen: &[usize],
        approach_edges: &[(Vec<f64>, f64)],
        n_fixed: usize,
        rng: &mut ChaCha8Rng,
    ) -> Option<(Roadmap, Vec<usize>)> {
        let dim = self.dim();
        let mut keep: Vec<usize> = vec![0, 1];
        keep.extend(2..n_fixed);
        for &i in chosen {
            if !keep.contains(&i) {
                keep.push(i);
            }
        }
        let idx = |i: usize| keep.iter().position(|&o| o == i).unwrap_or(0);
        let mut full = Roadmap {
            nodes: keep.iter().map(|&i| rm.nodes[i].clone()).collect(),
            adj: Vec::new(),
            edge_ok: HashMap::new(),
            fixed_cost: HashMap::new(),
        };
        // arm path edges are already validated; approach edges are fixed
        let mut forced = Vec::new();
        for w in chosen.windows(2) {
            let (a, b) = (idx(w[0]), idx(w[1]));
            full.edge_ok.insert((a.min(b), a.max(b)), true);
            forced.push((a, b));
        }
        for (i, (_, w)) in approach_edges.iter().enumerate() {
            let a = idx(2 + i);
            full.edge_ok.insert((1, a), true);
            full.fixed_cost.insert((1, a), *w);
            if !forced.contains(&(a, 1)) {
                forced.push((a, 1));
            }
        }
        let arm_path: Vec<Vec<f64>> = chosen.iter().map(|&i| rm.nodes[i].q.clone()).collect();
        self.sample_along(&mut full, &arm_path, rng);
        full.adj = vec![Vec::new(); full.nodes.len()];
        for (a, b) in forced {
            full.adj[a].push(b);
            full.adj[b].push(a);
        }
        self.connect(&mut full, dim, !approach_edges.is_empty(), 0);
        let (p2, exact2) = self.astar(&mut full);
        exact2.then_some((full, p2))
    }
}

/// The fixed edges goal (1) ↔ approach (2 + i), valid, priced by the dense
/// cost `approach_edges[i].1`.
fn fix_approach_edges(rm: &mut Roadmap, approach_edges: &[(Vec<f64>, f64)]) {
    for (i, (_, w)) in approach_edges.iter().enumerate() {
        let a = 2 + i;
        rm.edge_ok.insert((1, a), true);
        rm.fixed_cost.insert((1, a), *w);
        rm.adj[1].push(a);
        rm.adj[a].push(1);
    }
}
