//! The reusable search context shared by A*, JPS and block-based JPS: flat arrays indexed by
//! cell (g-cost, parent, a generation stamp) and a binary heap. A new query bumps the generation
//! instead of clearing memory, so repeated queries on the same (or a same-sized) grid cost
//! nothing to set up.

use crate::grid::OccupancyGrid;
use crate::path::{GridPath, PlanError, SQRT2, check_endpoints, octile};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

const NO_PARENT: u32 = u32::MAX;

/// Search state of one cell.
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct NodeState {
    g: f64,
    parent: u32,
    /// `stamp == generation`: seen this query (g valid); `stamp == generation + 1`: closed.
    stamp: u32,
}

/// An open-list entry: ordered so that `BinaryHeap` pops the lowest f, ties broken toward the
/// larger g (deeper nodes first, which finishes equal-f plateaus sooner).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Entry {
    f: f64,
    g: f64,
    idx: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&o.g))
            .then_with(|| o.idx.cmp(&self.idx))
    }
}

/// Reusable memory for grid searches. One context serves any number of queries, on any grids;
/// it grows to the largest grid seen.
#[derive(Debug, Default, Clone)]
pub struct SearchContext {
    pub(crate) width: u32,
    /// Per-cell state, one 16-byte record per cell (one cache access per relaxation).
    pub(crate) nodes: Vec<NodeState>,
    pub(crate) generation: u32,
    pub(crate) heap: BinaryHeap<Entry>,
    pub(crate) goal: (u32, u32),
    pub(crate) expanded: usize,
}

impl SearchContext {
    /// An empty context; its arrays are sized on the first query.
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a query on `grid`: checks the endpoints and resets the generation.
    pub(crate) fn begin(
        &mut self,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<(), PlanError> {
        check_endpoints(grid, start, goal)?;
        let n = grid.len();
        if self.nodes.len() < n {
            self.nodes.resize(n, NodeState::default());
        }
        if self.generation >= u32::MAX - 4 || self.generation == 0 {
            self.nodes.iter_mut().for_each(|s| s.stamp = 0);
            self.generation = 2;
        } else {
            self.generation += 2;
        }
        self.width = grid.width;
        self.heap.clear();
        self.goal = goal;
        self.expanded = 0;
        Ok(())
    }

    #[inline]
    pub(crate) fn idx(&self, c: u32, r: u32) -> u32 {
        r * self.width + c
    }

    #[inline]
    pub(crate) fn cell(&self, idx: u32) -> (u32, u32) {
        (idx % self.width, idx / self.width)
    }

    /// Relaxes cell `n` with cost `ng` from parent `p`; pushes it when improved.
    #[inline]
    pub(crate) fn relax(&mut self, n: (u32, u32), ng: f64, p: u32) {
        let i = self.idx(n.0, n.1) as usize;
        let gen_ = self.generation;
        let node = &mut self.nodes[i];
        if node.stamp == gen_ + 1 {
            return;
        }
        if node.stamp != gen_ || ng < node.g {
            *node = NodeState {
                g: ng,
                parent: p,
                stamp: gen_,
            };
            let f = ng + octile(n, self.goal);
            self.heap.push(Entry {
                f,
                g: ng,
                idx: i as u32,
            });
        }
    }

    /// Pops the best open node and closes it; `None` when the open list is empty.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<u32> {
        while let Some(e) = self.heap.pop() {
            let i = e.idx as usize;
            if self.nodes[i].stamp == self.generation + 1 {
                continue;
            }
            self.nodes[i].stamp = self.generation + 1;
            self.expanded += 1;
            return Some(e.idx);
        }
        None
    }

    /// The chain of cells from the start to `idx` through the parent pointers.
    pub(crate) fn chain_to(&self, idx: u32) -> Vec<(u32, u32)> {
        let mut out = vec![self.cell(idx)];
        let mut i = idx;
        while self.nodes[i as usize].parent != NO_PARENT {
            i = self.nodes[i as usize].parent;
            out.push(self.cell(i));
        }
        out.reverse();
        out
    }

    /// Seeds the open list with the start.
    pub(crate) fn push_start(&mut self, start: (u32, u32)) -> u32 {
        let i = self.idx(start.0, start.1);
        self.nodes[i as usize] = NodeState {
            g: 0.0,
            parent: NO_PARENT,
            stamp: self.generation,
        };
        self.heap.push(Entry {
            f: octile(start, self.goal),
            g: 0.0,
            idx: i,
        });
        i
    }

    /// The g-cost of a closed or open cell of this query.
    #[inline]
    pub(crate) fn g_of(&self, idx: u32) -> f64 {
        self.nodes[idx as usize].g
    }

    /// Whether the node has a parent (false for the start).
    #[inline]
    pub(crate) fn parent_of(&self, idx: u32) -> Option<u32> {
        let p = self.nodes[idx as usize].parent;
        (p != NO_PARENT).then_some(p)
    }

    /// A* with the octile heuristic on the 8-connected grid, no corner cutting.
    pub fn astar(
        &mut self,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<GridPath, PlanError> {
        crate::astar::run(self, grid, start, goal)
    }

    /// Jump Point Search (Harabor & Grastien 2011), no corner cutting, cell-by-cell jumps.
    pub fn jps(
        &mut self,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<GridPath, PlanError> {
        crate::jps::run(self, grid, start, goal, false)
    }

    /// Block-based JPS (Harabor & Grastien 2014): straight jumps scan 64 cells per word.
    pub fn jps_block(
        &mut self,
        grid: &OccupancyGrid,
        start: (u32, u32),
        goal: (u32, u32),
    ) -> Result<GridPath, PlanError> {
        crate::jps::run(self, grid, start, goal, true)
    }
}

/// Cost of a straight or diagonal run of `n` steps.
#[inline]
pub(crate) fn run_cost(n: u32, diagonal: bool) -> f64 {
    if diagonal { SQRT2 * n as f64 } else { n as f64 }
}
