//! The schedule of the element kernel's sweep: the element planes (k) cut into slabs of about
//! equal work in two phases, the even slabs in parallel and each odd one as soon as the two
//! even ones beside it are done (module docs of [`super`]), and the check that makes the
//! unsafe scatter sound: no node in two slabs of one phase.

use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::super::grid::Grid;

/// A slab: its element planes (k) and their non-void rows (j, k) in memory order.
struct Slab {
    planes: Range<usize>,
    rows: Vec<(usize, usize)>,
}

/// The slabs of each of the two phases, of a grid of `last` element planes.
pub(super) struct Slabs {
    phases: [Vec<Slab>; 2],
    last: usize,
}

impl Slabs {
    /// The element rows that `keep` keeps, in slabs of whole element planes for the two phases
    /// (slabs 0, 2, ... in the first; every slab at least one plane, so two slabs of one phase are
    /// never adjacent): about four slabs per thread and phase, cut where the rows' work (their
    /// count) is about equal.
    pub(super) fn new(g: &Grid, keep: impl Fn(usize, usize) -> bool) -> Self {
        let [_, ey, ez] = g.shape();
        let planes: Vec<Vec<(usize, usize)>> = (0..ez)
            .map(|k| (0..ey).filter(|&j| keep(j, k)).map(|j| (j, k)).collect())
            .collect();
        let total: usize = planes.iter().map(Vec::len).sum();
        let count = (8 * rayon::current_num_threads()).min(ez);
        let mut phases = [Vec::new(), Vec::new()];
        let (mut rows, mut start, mut done) = (Vec::new(), 0, 0);
        for (k, plane) in planes.into_iter().enumerate() {
            done += plane.len();
            rows.extend(plane);
            let closed = phases[0].len() + phases[1].len();
            if k + 1 == ez || done * count >= (closed + 1) * total {
                phases[closed % 2].push(Slab {
                    planes: start..k + 1,
                    rows: std::mem::take(&mut rows),
                });
                start = k + 1;
            }
        }
        let slabs = Self { phases, last: ez };
        slabs.check(g);
        slabs
    }

    /// Asserts that no node belongs to two slabs of one phase (the soundness of the unsafe
    /// scatter), one pass over the slabs' nodes per phase, and that the slabs complete every
    /// node plane once.
    fn check(&self, g: &Grid) {
        let line = g.x.nodes().len();
        let last = g.shape()[2];
        let mut updates = vec![0; last + 1];
        for (phase, slabs) in self.phases.iter().enumerate() {
            let mut owner = vec![usize::MAX; g.node_count()];
            for (s, slab) in slabs.iter().enumerate() {
                for p in completed_planes(&slab.planes, phase, last) {
                    updates[p] += 1;
                }
                for &(j, k) in &slab.rows {
                    for (dj, dk) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let first = g.node(0, j + dj, k + dk);
                        for n in &mut owner[first..first + line] {
                            assert!(
                                *n == usize::MAX || *n == s,
                                "two slabs of one phase share a node: the scatter would race"
                            );
                            *n = s;
                        }
                    }
                }
            }
        }
        assert!(
            updates.iter().all(|&n| n == 1),
            "every node plane is completed once: {updates:?}"
        );
    }

    /// The two phases of slabs: `row(j, k)` for each row of a slab in memory order, then
    /// `completed` with the node planes the slab completed (see [`ElementKernel::sweep`](super::ElementKernel::sweep)). A slab of
    /// the second phase starts as soon as the two of the first beside it are done (it shares
    /// nodes with no other), not after the whole first phase: no thread waits at the phase
    /// boundary while another finishes the first phase's last slab.
    pub(super) fn sweep(
        &self,
        row: impl Fn(usize, usize) + Sync,
        completed: impl Fn(Range<usize>) + Sync,
    ) {
        let last = self.last;
        let [first, second] = &self.phases;
        let run = |slab: &Slab, phase: usize| {
            for &(j, k) in &slab.rows {
                row(j, k);
            }
            completed(completed_planes(&slab.planes, phase, last));
        };
        // Second-phase slab s lies between first-phase slabs s and s + 1 (`slabs`): how many
        // of them are still running.
        let waiting: Vec<AtomicUsize> = (0..second.len())
            .map(|s| AtomicUsize::new(1 + usize::from(s + 1 < first.len())))
            .collect();
        let (run, waiting) = (&run, &waiting);
        rayon::scope(|scope| {
            for (s, slab) in first.iter().enumerate() {
                scope.spawn(move |scope| {
                    run(slab, 0);
                    for t in [s.checked_sub(1), Some(s)].into_iter().flatten() {
                        // The last of a slab's two neighbours to finish starts it (AcqRel:
                        // it sees both neighbours' writes).
                        if t < second.len() && waiting[t].fetch_sub(1, Ordering::AcqRel) == 1 {
                            scope.spawn(move |_| run(&second[t], 1));
                        }
                    }
                });
            }
        });
    }
}

/// The node planes whose forces slab `planes` of `phase` completes, of a grid of `last`
/// element planes: the first phase's slabs their inner planes (and the grid's first and last
/// plane), the second phase's, which see their neighbours done, all theirs.
fn completed_planes(planes: &Range<usize>, phase: usize, last: usize) -> Range<usize> {
    if phase == 1 {
        planes.start..planes.end + 1
    } else {
        let start = if planes.start == 0 {
            0
        } else {
            planes.start + 1
        };
        let end = if planes.end == last {
            last + 1
        } else {
            planes.end
        };
        start..end.max(start)
    }
}
