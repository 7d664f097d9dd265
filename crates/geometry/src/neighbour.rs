//! Neighbour search: a cell list plus a Verlet list with a skin (LAMMPS `neighbor skin bin`,
//! `neigh_modify every 1 check yes`).
//!
//! The list is a *half* list in compressed-row form: pair (i, j) is stored once, by its
//! *owner*. Between ordinary grains (no larger than four times the median radius) the larger
//! index owns the pair, and searches a box of half-width r_i + r_max + skin (r_max: the
//! largest ordinary radius); a larger body (an indenter, a ball) owns all its pairs with
//! ordinary grains, and among such bodies the larger (radius, index) owns, searching
//! 2 r_i + skin, which holds every partner with r_j ≤ r_i. So the search is correct for any
//! size ratio (a 10 mm indenter among 1 mm grains) while the cell size stays that of the
//! ordinary grains; and since particles near in space tend to be near in index, a
//! particle's incoming contacts lie in a few runs of the list, which the force gather reads
//! far faster than contacts scattered by radius.
//!
//! A reverse index (`incoming`, built on request: [`NeighbourList::keep_incoming`]) lists, for
//! every particle, the contacts in which it is the partner. Gathering forces per particle
//! over owned then incoming contacts in index order gives sums whose order does not depend
//! on the thread count.

use crate::math::Vector;
use crate::parallel::{run_items, split_at_bounds};

/// User settings of the neighbour search (LAMMPS: the neighbour cutoff is the force cutoff
/// plus the skin, and the list is rebuilt when a particle has moved half the skin).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NeighbourSettings {
    /// Skin distance (m). The list is rebuilt when any particle has moved more than half of
    /// it since the last build.
    pub skin: f64,
    /// The longest reach of a law beyond contact (m; a cohesive law's range, 0 for
    /// repulsive laws). A pair is a candidate while its gap is below `range + skin`.
    pub range: f64,
}

/// A (particle, wall) pair within the skin, found at the last rebuild.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct WallCandidate {
    /// Index of the particle.
    pub particle: u32,
    /// Index of the wall.
    pub wall: u32,
}

/// Verlet list of candidate pairs, rebuilt from a cell list when the skin is used up.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    /// Skin distance (m): half of it is the drift that calls for a rebuild.
    pub skin: f64,
    /// The longest reach of a law beyond contact (m), searched in addition to the skin.
    pub range: f64,
    /// `partners[offsets[i]..offsets[i + 1]]` are the partners owned by particle i, ascending.
    pub offsets: Vec<u32>,
    /// Partner index of each candidate pair (the pair's index is its contact index).
    pub partners: Vec<u32>,
    /// Owner of each candidate pair (same length as `partners`).
    pub owners: Vec<u32>,
    /// Build the reverse index `incoming` (off by default: the explicit solver gathers only
    /// the contacts outside a work item, and the index costs about 20 B per particle).
    pub keep_incoming: bool,
    /// `incoming[incoming_offsets[p]..incoming_offsets[p + 1]]` are the contact indices in
    /// which p is the partner, ascending (empty unless `keep_incoming`).
    pub incoming_offsets: Vec<u32>,
    /// See `incoming_offsets`.
    pub incoming: Vec<u32>,
    /// Offsets of the list before the last rebuild (for history transfer).
    pub previous_offsets: Vec<u32>,
    /// Partners of the list before the last rebuild (for history transfer).
    pub previous_partners: Vec<u32>,
    /// Positions at the last build (m).
    reference: Vec<Vector>,
    /// Number of builds so far.
    pub builds: u64,
    cells: CellGrid,
}

#[derive(Clone, Debug, Default)]
struct CellGrid {
    origin: Vector,
    size: f64,
    /// Largest radius among the ordinary grains (m).
    ordinary: f64,
    /// The radii (m) `ordinary` was found from: it is found again only when they change (it
    /// takes a serial median of every radius, too slow for every rebuild).
    radii_seen: Vec<f64>,
    nx: usize,
    ny: usize,
    /// `items[start[c]..start[c + 1]]` are the particles in cell c, in ascending index (the
    /// owned-partner search relies on the order).
    start: Vec<u32>,
    /// See `start`.
    items: Vec<u32>,
}

/// Particles are processed in blocks of this many for parallel builds; the result does not
/// depend on it or on the thread count. The blocks are shared out by
/// [`run_items`], so that a thread that runs out of work takes the next one.
pub const BUILD_BLOCK: usize = 2048;

impl NeighbourList {
    /// An empty list with the given skin and range (m).
    pub fn new(settings: NeighbourSettings) -> Self {
        Self {
            skin: settings.skin,
            range: settings.range,
            ..Default::default()
        }
    }

    /// The gap (m) below which a pair is listed: range + skin. Each particle may then move
    /// half the skin before a pair that was not listed could come within the range.
    pub fn search_gap(&self) -> f64 {
        self.range + self.skin
    }

    /// Whether the list must be rebuilt: never built, particle count changed, or some particle
    /// moved more than skin/2 since the last build.
    pub fn needs_rebuild(&self, positions: &[Vector]) -> bool {
        let Some((reference, limit2)) = self.drift_reference(positions.len()) else {
            return true;
        };
        let blocks: Vec<_> = positions
            .chunks(BUILD_BLOCK)
            .zip(reference.chunks(BUILD_BLOCK))
            .collect();
        let moved = run_items(blocks, true, |(p, r)| {
            // no early exit: the branch-free scan vectorises, and a rebuild is rare
            p.iter().zip(r).fold(false, |moved, (a, b)| {
                moved | moved_beyond((*a - *b).length_squared(), limit2)
            })
        });
        moved.contains(&true)
    }

    /// The positions at the last build (m) and the squared half skin (m²), for a drift that
    /// does the test of [`Self::needs_rebuild`] in its own pass over n particles; `None`
    /// where the list must be built whatever the positions (never built, or n changed).
    pub fn drift_reference(&self, n: usize) -> Option<(&[Vector], f64)> {
        (self.builds > 0 && self.reference.len() == n)
            .then_some((self.reference.as_slice(), self.drift_limit2()))
    }

    /// The squared drift (m²) that calls for a rebuild: (skin / 2)², for particles and walls.
    pub fn drift_limit2(&self) -> f64 {
        0.25 * self.skin * self.skin
    }

    /// Number of candidate pairs.
    pub fn len(&self) -> usize {
        self.partners.len()
    }

    /// Whether there are no candidate pairs.
    pub fn is_empty(&self) -> bool {
        self.partners.is_empty()
    }

    /// Rebuild from the current positions (m) and radii (m). The previous lists are kept in
    /// `previous_*` so per-contact history can be carried over with [`Self::carry_over`].
    ///
    /// Every pass but the cell grid's counting sort runs in blocks of `BUILD_BLOCK` (2,048)
    /// particles on the pool's threads: the search, then the blocks' rows joined into one
    /// list (each block knows where its rows start from the blocks before it).
    pub fn build(&mut self, positions: &[Vector], radii: &[f64]) {
        let n = positions.len();
        self.cells.rebuild(positions, radii, self.search_gap());
        std::mem::swap(&mut self.previous_offsets, &mut self.offsets);
        std::mem::swap(&mut self.previous_partners, &mut self.partners);

        let cells = &self.cells;
        let gap = self.search_gap();
        let block_starts: Vec<usize> = (0..n).step_by(BUILD_BLOCK).collect();
        let blocks: Vec<(Vec<u32>, Vec<u32>)> = run_items(block_starts, true, |lo| {
            let hi = (lo + BUILD_BLOCK).min(n);
            let mut counts = Vec::with_capacity(hi - lo);
            let mut partners = Vec::with_capacity(4 * (hi - lo));
            for i in lo..hi {
                let before = partners.len();
                cells.owned_partners(i, positions, radii, gap, &mut partners);
                partners[before..].sort_unstable();
                counts.push((partners.len() - before) as u32);
            }
            (counts, partners)
        });
        // the grid is needed again only at the next build: freed now, it is not held
        // through the history carry-over, the moment of peak memory
        self.cells.start = Vec::new();
        self.cells.items = Vec::new();
        self.join_blocks(n, &blocks);
        drop(blocks);
        self.rebuild_incoming(n);
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.builds += 1;
    }

    /// Join the blocks' rows (each block's row lengths and partners) into `offsets`,
    /// `partners` and `owners`, every block writing its own part.
    fn join_blocks(&mut self, n: usize, blocks: &[(Vec<u32>, Vec<u32>)]) {
        let mut first_pair = Vec::with_capacity(blocks.len() + 1);
        first_pair.push(0usize);
        for (_, partners) in blocks {
            first_pair.push(first_pair[first_pair.len() - 1] + partners.len());
        }
        let total = first_pair[blocks.len()];
        self.offsets.clear();
        self.offsets.resize(n + 1, 0);
        // zeroed allocations: their pages are first touched by the block that fills them
        // (the old owners go first, so that the two are never held together)
        self.owners = Vec::new();
        self.partners = vec![0; total];
        self.owners = vec![0; total];
        let pieces: Vec<_> = self.offsets[1..]
            .chunks_mut(BUILD_BLOCK)
            .zip(split_at_bounds(&mut self.partners, &first_pair))
            .zip(split_at_bounds(&mut self.owners, &first_pair))
            .zip(blocks)
            .enumerate()
            .collect();
        run_items(
            pieces,
            true,
            |(b, (((offsets, partners), owners), block))| {
                let (counts, found) = block;
                let mut end = first_pair[b] as u32;
                let mut row_start = 0;
                for (i, (offset, &count)) in offsets.iter_mut().zip(counts).enumerate() {
                    end += count;
                    *offset = end;
                    let row = row_start..row_start + count as usize;
                    owners[row].fill((b * BUILD_BLOCK + i) as u32);
                    row_start += count as usize;
                }
                partners.copy_from_slice(found);
            },
        );
    }

    /// The reverse index, when asked for ([`Self::keep_incoming`]).
    fn rebuild_incoming(&mut self, n: usize) {
        if !self.keep_incoming {
            self.incoming_offsets = Vec::new();
            self.incoming = Vec::new();
            return;
        }
        // counting sort of contact indices by partner: ascending within each partner
        self.incoming_offsets.clear();
        self.incoming_offsets.resize(n + 1, 0);
        for &j in &self.partners {
            self.incoming_offsets[j as usize + 1] += 1;
        }
        for p in 0..n {
            self.incoming_offsets[p + 1] += self.incoming_offsets[p];
        }
        let mut cursor: Vec<u32> = self.incoming_offsets[..n].to_vec();
        self.incoming.clear();
        self.incoming.resize(self.partners.len(), 0);
        for (k, &j) in self.partners.iter().enumerate() {
            let slot = &mut cursor[j as usize];
            self.incoming[*slot as usize] = k as u32;
            *slot += 1;
        }
    }

    /// Free the list before the last rebuild once its data are carried over: it is needed
    /// again only at the next rebuild, which makes its own, and the memory it holds meanwhile
    /// is part of the run's peak.
    pub fn release_previous(&mut self) {
        self.previous_offsets = Vec::new();
        self.previous_partners = Vec::new();
    }

    /// Carry per-contact data over the last rebuild: a pair present in both lists keeps its
    /// value, a new pair starts from zero. A merge over the sorted rows, no hashing.
    ///
    /// The new array is allocated zeroed (`calloc`, fresh pages from the system), not filled:
    /// a fill would be a serial pass over every page at each rebuild, where zeroed pages are
    /// first touched by the threads of the merge and of the force kernel.
    pub fn carry_over<T: Copy + bytemuck::Zeroable + Send + Sync>(&self, old: &[T]) -> Vec<T> {
        let n = self.offsets.len().saturating_sub(1);
        let mut new: Vec<T> = bytemuck::zeroed_vec(self.partners.len());
        if self.previous_offsets.len() != n + 1 || old.len() != self.previous_partners.len() {
            return new;
        }
        // one slice per block of particles (not per particle: that index would cost 16 B
        // per particle at the rebuild, the moment of peak memory)
        let bounds: Vec<usize> = (0..n)
            .step_by(BUILD_BLOCK)
            .chain([n])
            .map(|p| self.offsets[p] as usize)
            .collect();
        let blocks: Vec<_> = split_at_bounds(&mut new, &bounds)
            .into_iter()
            .enumerate()
            .collect();
        run_items(blocks, true, |(b, block)| {
            let lo = b * BUILD_BLOCK;
            let base = self.offsets[lo] as usize;
            for i in lo..(lo + BUILD_BLOCK).min(n) {
                let (nlo, nhi) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
                let (olo, ohi) = (
                    self.previous_offsets[i] as usize,
                    self.previous_offsets[i + 1] as usize,
                );
                merge_row(
                    &self.partners[nlo..nhi],
                    &mut block[nlo - base..nhi - base],
                    &self.previous_partners[olo..ohi],
                    &old[olo..ohi],
                );
            }
        });
        new
    }
}

/// Copy into `values` (aligned with the sorted `partners`) the value of each partner found
/// in the sorted `old_partners`.
fn merge_row<T: Copy>(partners: &[u32], values: &mut [T], old_partners: &[u32], old: &[T]) {
    let (mut a, mut b) = (0, 0);
    while a < partners.len() && b < old_partners.len() {
        match partners[a].cmp(&old_partners[b]) {
            std::cmp::Ordering::Less => a += 1,
            std::cmp::Ordering::Greater => b += 1,
            std::cmp::Ordering::Equal => {
                values[a] = old[b];
                a += 1;
                b += 1;
            }
        }
    }
}

/// Whether a squared displacement exceeds the limit; NaN counts as exceeding (so a
/// non-finite state forces a rebuild instead of hiding).
#[inline]
pub fn moved_beyond(displacement2: f64, limit2: f64) -> bool {
    // `|`, not `||`: no branch, so that scans over many particles vectorise
    displacement2.is_nan() | (displacement2 > limit2)
}

/// Whether particle i owns the pair with j (see the module docs): between ordinary grains
/// (radius ≤ `ordinary`) the larger index; a larger body over an ordinary grain; between
/// larger bodies the larger (radius, index) key.
#[inline]
fn owns(i: usize, j: usize, radii: &[f64], ordinary: f64) -> bool {
    let (ri, rj) = (radii[i], radii[j]);
    match (ri > ordinary, rj > ordinary) {
        (false, false) => j < i,
        (true, false) => true,
        (false, true) => false,
        (true, true) => rj < ri || (rj == ri && j < i),
    }
}

impl CellGrid {
    fn rebuild(&mut self, positions: &[Vector], radii: &[f64], gap: f64) {
        let n = positions.len();
        let empty = (
            Vector::splat(f64::INFINITY),
            Vector::splat(f64::NEG_INFINITY),
        );
        let join = |(lo, hi): (Vector, Vector), (a, b): (Vector, Vector)| (lo.min(a), hi.max(b));
        let boxes = run_items(positions.chunks(BUILD_BLOCK).collect(), true, |block| {
            block.iter().fold(empty, |bounds, &p| join(bounds, (p, p)))
        });
        let (mut lo, mut hi) = boxes.into_iter().fold(empty, join);
        if n == 0 {
            lo = Vector::ZERO;
            hi = Vector::ZERO;
        }
        if self.radii_seen != radii {
            self.ordinary = ordinary_max_radius(radii);
            self.radii_seen.clear();
            self.radii_seen.extend_from_slice(radii);
        }
        let mut size = 2.0 * self.ordinary + gap;
        let extent = (hi - lo).max(Vector::splat(size));
        // Keep the grid at most a few cells per particle, whatever the spread.
        let max_cells = (4 * n + 16) as f64;
        if (extent.x / size) * (extent.y / size) > max_cells {
            size = (extent.x * extent.y / max_cells).sqrt();
        }
        self.origin = lo;
        self.size = size;
        self.nx = ((extent.x / size) as usize + 1).max(1);
        self.ny = ((extent.y / size) as usize + 1).max(1);
        let ncells = self.nx * self.ny;
        let mut cell_of = vec![0u32; n];
        let pieces: Vec<_> = cell_of
            .chunks_mut(BUILD_BLOCK)
            .zip(positions.chunks(BUILD_BLOCK))
            .collect();
        run_items(pieces, true, |(cells, block)| {
            for (c, p) in cells.iter_mut().zip(block) {
                *c = self.cell_index(*p) as u32;
            }
        });
        // the counting sort by cell: serial (a scatter), about a tenth of the build
        self.start.clear();
        self.start.resize(ncells + 1, 0);
        for &c in &cell_of {
            self.start[c as usize + 1] += 1;
        }
        for c in 0..ncells {
            self.start[c + 1] += self.start[c];
        }
        let mut cursor: Vec<u32> = self.start[..ncells].to_vec();
        self.items.clear();
        self.items.resize(n, 0);
        for (i, &c) in cell_of.iter().enumerate() {
            let slot = &mut cursor[c as usize];
            self.items[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    #[inline]
    fn cell_coords(&self, p: Vector) -> (usize, usize) {
        let q = (p - self.origin) / self.size;
        let cx = (q.x.max(0.0) as usize).min(self.nx - 1);
        let cy = (q.y.max(0.0) as usize).min(self.ny - 1);
        (cx, cy)
    }

    #[inline]
    fn cell_index(&self, p: Vector) -> usize {
        let (cx, cy) = self.cell_coords(p);
        cy * self.nx + cx
    }

    /// Push the partners owned by i that lie within r_i + r_j + gap (m: range + skin).
    fn owned_partners(
        &self,
        i: usize,
        positions: &[Vector],
        radii: &[f64],
        gap: f64,
        out: &mut Vec<u32>,
    ) {
        let xi = positions[i];
        let ri = radii[i];
        let ordinary = self.ordinary;
        let reach = if ri > ordinary {
            2.0 * ri + gap
        } else {
            ri + ordinary + gap
        };
        let (cx0, cy0) = self.cell_coords(xi - Vector::splat(reach));
        let (cx1, cy1) = self.cell_coords(xi + Vector::splat(reach));
        let within = |j: usize| {
            let range = ri + radii[j] + gap;
            (positions[j] - xi).length_squared() < range * range
        };
        if ri > ordinary {
            for cy in cy0..=cy1 {
                let row = cy * self.nx;
                for &j in self.span(row + cx0, row + cx1) {
                    let j = j as usize;
                    if owns(i, j, radii, ordinary) && within(j) {
                        out.push(j as u32);
                    }
                }
            }
            return;
        }
        // An ordinary grain owns the ordinary grains of smaller index. Whether a candidate
        // is kept is close to a coin toss, so it is decided without a branch: each candidate
        // is written at the cursor, which moves on only if it is kept (with a branch per
        // candidate, the list build took a quarter more samples in a profile of the bench).
        for cy in cy0..=cy1 {
            let row = cy * self.nx;
            let span = self.span(row + cx0, row + cx1);
            let mut kept = out.len();
            out.extend_from_slice(span);
            for &j in span {
                let ju = j as usize;
                let keep = (ju < i) & (radii[ju] <= ordinary) & within(ju);
                out[kept] = j;
                kept += keep as usize;
            }
            out.truncate(kept);
        }
    }

    /// The particles of cells `first..=last` of one row: consecutive cells of a row hold
    /// consecutive runs of `items`.
    #[inline]
    fn span(&self, first: usize, last: usize) -> &[u32] {
        &self.items[self.start[first] as usize..self.start[last + 1] as usize]
    }
}

/// Largest radius among the ordinary grains: those no larger than four times the median.
/// Larger bodies (indenters, balls) search more cells instead of inflating every cell.
fn ordinary_max_radius(radii: &[f64]) -> f64 {
    if radii.is_empty() {
        return 0.0;
    }
    let mut sorted = radii.to_vec();
    let mid = sorted.len() / 2;
    let (_, median, _) = sorted.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    let limit = 4.0 * *median;
    radii
        .iter()
        .copied()
        .filter(|r| *r <= limit)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_force(positions: &[Vector], radii: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        let ordinary = ordinary_max_radius(radii);
        for i in 0..positions.len() {
            for j in 0..positions.len() {
                if i != j && owns(i, j, radii, ordinary) {
                    let range = radii[i] + radii[j] + skin;
                    if (positions[i] - positions[j]).length_squared() < range * range {
                        pairs.push((i as u32, j as u32));
                    }
                }
            }
        }
        pairs.sort_unstable();
        pairs
    }

    /// The listed (owner, partner) pairs, sorted.
    fn sorted_pairs(list: &NeighbourList) -> Vec<(u32, u32)> {
        let mut pairs: Vec<(u32, u32)> = list
            .owners
            .iter()
            .copied()
            .zip(list.partners.iter().copied())
            .collect();
        pairs.sort_unstable();
        pairs
    }

    fn lcg_points(n: usize, seed: u64) -> (Vec<Vector>, Vec<f64>) {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut p = Vec::new();
        let mut r = Vec::new();
        for _ in 0..n {
            p.push(Vector::new(next() * 20.0, next() * 10.0));
            r.push(0.3 + 0.4 * next());
        }
        (p, r)
    }

    #[test]
    fn matches_brute_force_for_polydisperse_discs_and_a_big_body() {
        let (mut p, mut r) = lcg_points(600, 7);
        // a large indenter among the grains
        p.push(Vector::new(10.0, 5.0));
        r.push(4.0);
        let mut list = NeighbourList::new(NeighbourSettings {
            skin: 0.1,
            range: 0.0,
        });
        list.build(&p, &r);
        assert_eq!(sorted_pairs(&list), brute_force(&p, &r, 0.1));
        // the big body found its partners
        assert!(list.offsets[601] - list.offsets[600] > 10);
    }

    /// The largest ordinary radius is kept between builds while the radii stay the same;
    /// grains that grow are searched with their new size at the next build.
    #[test]
    fn grains_that_grow_are_searched_with_their_new_size() {
        let (p, mut r) = lcg_points(600, 7);
        let mut list = NeighbourList::new(NeighbourSettings {
            skin: 0.1,
            range: 0.0,
        });
        list.build(&p, &r);
        r.iter_mut().for_each(|r| *r *= 1.5);
        list.build(&p, &r);
        assert_eq!(sorted_pairs(&list), brute_force(&p, &r, 0.1));
    }

    #[test]
    fn incoming_index_lists_every_contact_once() {
        let (p, r) = lcg_points(300, 3);
        let mut list = NeighbourList::new(NeighbourSettings {
            skin: 0.2,
            range: 0.0,
        });
        list.keep_incoming = true;
        list.build(&p, &r);
        let mut seen = vec![0u32; list.len()];
        for pp in 0..p.len() {
            for &k in &list.incoming
                [list.incoming_offsets[pp] as usize..list.incoming_offsets[pp + 1] as usize]
            {
                assert_eq!(list.partners[k as usize] as usize, pp);
                seen[k as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
    }

    /// Until the list asks for a rebuild, every pair within a law's range is listed, for a
    /// range longer than the skin too. (Each particle is moved towards or away from its
    /// neighbours in small random steps; the list is rebuilt whenever it asks.)
    #[test]
    fn every_pair_within_the_range_is_listed_until_a_rebuild_is_due() {
        for (skin, range) in [(0.1, 0.0), (0.1, 0.05), (0.05, 0.4)] {
            let (mut p, r) = lcg_points(150, 5);
            let mut list = NeighbourList::new(NeighbourSettings { skin, range });
            list.build(&p, &r);
            let mut s = 99u64;
            let mut next = || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            for _ in 0..200 {
                for x in p.iter_mut() {
                    *x += Vector::new(next(), next()) * (0.2 * skin);
                }
                if list.needs_rebuild(&p) {
                    list.build(&p, &r);
                }
                let listed: std::collections::HashSet<(u32, u32)> = list
                    .owners
                    .iter()
                    .zip(&list.partners)
                    .map(|(&a, &b)| (a.min(b), a.max(b)))
                    .collect();
                for (i, j) in brute_force(&p, &r, range) {
                    assert!(
                        listed.contains(&(i.min(j), i.max(j))),
                        "skin {skin}, range {range}: pair ({i}, {j}) within the range is not listed"
                    );
                }
            }
        }
    }

    #[test]
    fn rebuild_triggers_after_half_skin_and_history_carries_over() {
        let (mut p, r) = lcg_points(200, 11);
        let mut list = NeighbourList::new(NeighbourSettings {
            skin: 0.2,
            range: 0.0,
        });
        list.build(&p, &r);
        assert!(!list.needs_rebuild(&p));
        let hist: Vec<u64> = (0..list.len() as u64).map(|k| k + 1).collect();
        let old_pairs: Vec<(u32, u32)> = list
            .owners
            .iter()
            .zip(&list.partners)
            .map(|(a, b)| (*a, *b))
            .collect();
        p[5].x += 0.11;
        assert!(list.needs_rebuild(&p));
        list.build(&p, &r);
        let carried = list.carry_over(&hist);
        for (k, value) in carried.iter().enumerate() {
            let pair = (list.owners[k], list.partners[k]);
            match old_pairs.iter().position(|q| *q == pair) {
                Some(old_k) => assert_eq!(*value, hist[old_k]),
                None => assert_eq!(*value, 0),
            }
        }
    }

    #[test]
    fn nan_position_forces_rebuild() {
        let (mut p, r) = lcg_points(10, 1);
        let mut list = NeighbourList::new(NeighbourSettings {
            skin: 0.2,
            range: 0.0,
        });
        list.build(&p, &r);
        p[3].x = f64::NAN;
        assert!(list.needs_rebuild(&p));
    }
}
