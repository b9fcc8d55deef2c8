//! The kernel inputs that come from the parameter splines as one table: for each piece of the
//! shared knots, one row per spline-read input slot (where it goes, the coefficients of its
//! derivative, the scale), grouped by derivative order so that each order is a few
//! branch-free loops of independent multiply-adds over contiguous rows (those with scale 1
//! first, without the product). Slots of one order with scale 1 that are four in a row are a
//! [`Quad`] instead: their four values computed side by side and stored together (one 256-bit
//! register in the RHS's AVX2 and AVX-512 copies).
//!
//! Each slot performs the same floating-point operations in the same order as
//! [`Spline::jet_in`] followed by the flaring scale, so the values are the same to the bit.
//!
//! [`SplineTable::fill_lanes`] does the same for [`LANES`] points at once: one branch-free
//! knot search for all lanes ([`intervals_lanes`]), then spline by spline every slot that reads
//! it, for all lanes, from a copy of the table laid out for lanes ([`LaneSplines`]: each
//! coefficient of a spline over all pieces contiguous, so that a lane's coefficient is one load
//! at its piece), with the arithmetic element-wise on `[f64; LANES]` so that it runs in one
//! vector register.

use crate::surface::kernel::{Lanes, LANES};
use crate::surface::spline::{interval_counted, intervals_lanes, Spline};

/// One input slot on one piece: the coefficients of the derivative it reads (`4 - order` of
/// them, see [`coefficients_of`]) and the scale.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row<const N: usize> {
    slot: usize,
    c: [f64; N],
    scale: f64,
}

impl<const N: usize> Row<N> {
    /// The row of `read` on `piece`.
    fn of(&(slot, spline, order, scale): &Read, piece: usize) -> Row<N> {
        let c = coefficients_of(order, spline.pieces()[piece]);
        Row {
            slot,
            c: std::array::from_fn(|i| c[i]),
            scale,
        }
    }
}

/// Four input slots in a row (`start` to `start + 3`), of one derivative order on one piece and
/// with scale 1: `c[i][j]` is coefficient `i` of the derivative slot `start + j` reads (see
/// [`coefficients_of`]). Their values are one element-wise loop and four consecutive stores,
/// which the compiler keeps in one 256-bit register (two of 128 bits in the baseline).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Quad<const N: usize> {
    start: usize,
    c: [[f64; 4]; N],
}

impl<const N: usize> Quad<N> {
    /// The quad of `reads` (four slots in a row, one order, scale 1) on `piece`.
    fn of(reads: &[Read; 4], piece: usize) -> Quad<N> {
        let per_slot =
            reads.map(|(_, spline, order, _)| coefficients_of(order, spline.pieces()[piece]));
        Quad {
            start: reads[0].0,
            c: std::array::from_fn(|i| std::array::from_fn(|j| per_slot[j][i])),
        }
    }
}

/// A slot a spline fills: (input slot, spline, derivative order, scale).
pub type Read<'a> = (usize, &'a Spline, usize, f64);

/// The reads of each order below 3 with scale 1 that are four slots in a row (in the order of
/// the slots), as quads; and every other read, as rows: those with scale 1 first, order by
/// order, then the others in their order.
fn layout<'a>(slots: &[Read<'a>]) -> ([Vec<[Read<'a>; 4]>; 3], Vec<Read<'a>>) {
    let mut quads: [Vec<[Read; 4]>; 4] = Default::default();
    let mut rows = Vec::new();
    for (k, quads) in quads.iter_mut().enumerate() {
        let mut plain: Vec<Read> = slots
            .iter()
            .filter(|&&(_, _, order, scale)| order.min(3) == k && scale == 1.0)
            .copied()
            .collect();
        plain.sort_by_key(|&(slot, ..)| slot);
        let mut at = 0;
        while at < plain.len() {
            let run = 1 + plain[at..]
                .windows(2)
                .take_while(|w| w[1].0 == w[0].0 + 1)
                .count();
            let in_quads = if k < 3 { run / 4 * 4 } else { 0 };
            for q in plain[at..at + in_quads].chunks_exact(4) {
                quads.push([q[0], q[1], q[2], q[3]]);
            }
            rows.extend_from_slice(&plain[at + in_quads..at + run]);
            at += run;
        }
    }
    rows.extend(slots.iter().filter(|&&(.., scale)| scale != 1.0));
    let [values, first, second, _] = quads;
    ([values, first, second], rows)
}

/// The spline-read slots of a surface's inputs, all pieces in one contiguous table per order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SplineTable {
    knots: Vec<f64>,
    /// Piece after piece, the rows of each order: `counts[k]` rows per piece, the first
    /// `unscaled[k]` of them with scale 1 (a product with 1 gives its factor's bits, for every
    /// value a spline computes: only a signalling NaN would change, and none arises; so
    /// [`SplineTable::fill`] leaves it out of their values and of their path to the kernel).
    values: Vec<Row<4>>,
    first: Vec<Row<3>>,
    second: Vec<Row<2>>,
    third: Vec<Row<1>>,
    counts: [usize; 4],
    unscaled: [usize; 4],
    /// Piece after piece, the slots of each order with scale 1 that are four in a row, taken
    /// out of the rows above: `quads[k]` per piece.
    values4: Vec<Quad<4>>,
    first4: Vec<Quad<3>>,
    second4: Vec<Quad<2>>,
    quads: [usize; 3],
    /// The same slots laid out for [`SplineTable::fill_lanes`].
    lanes: LaneSplines,
    /// One more than the largest slot (0 without slots): `fill_lanes` checks `out` once.
    slot_end: usize,
}

/// The slots laid out for lanes, spline by spline: each spline read by some slot, its 4 cubic
/// coefficients (c0, c1, c2, c3), each over all pieces padded with zeros to a multiple of 4
/// (`stride`): coefficient `i` of spline `j` on piece `p` at `(4 j + i) stride + p`, and for
/// each derivative order the slot (and scale) that reads it. With at most 4 pieces a
/// coefficient is one vector, which [`Avx2`] permutes into the lanes' pieces: 4 permutes give
/// every derivative of a spline (the derivatives' coefficients 2 c2, 3 c3, 6 c3 multiplied in
/// the lanes, the same bits as [`coefficients_of`]'s).
#[derive(Clone, Debug, PartialEq, Default)]
struct LaneSplines {
    /// The splines read at orders 0, 1 and 2 (not 3), each with scale 1 (a product with 1
    /// gives its factor's bits, so it is left out): the slots of orders 0, 1, 2. Their
    /// columns come first.
    plain: Vec<[usize; 3]>,
    /// The other splines, per order 0 to 3: (slot, scale), or none when no slot reads that
    /// order.
    reads: Vec<Reads>,
    columns: Vec<f64>,
    /// The first knot of each piece, padded like a column (u = s - knot at the lane's piece).
    knots: Vec<f64>,
}

/// Per derivative order 0 to 3 of one spline: the (slot, scale) that reads it, if any.
type Reads = [Option<(usize, f64)>; 4];

/// The slots of orders 0, 1, 2 of a spline that [`LaneSplines::plain`] can hold.
fn plain(reads: &Reads) -> Option<[usize; 3]> {
    match *reads {
        [Some((v, 1.0)), Some((d1, 1.0)), Some((d2, 1.0)), None] => Some([v, d1, d2]),
        _ => None,
    }
}

/// The coefficients of derivative `order` of the cubic c0 + c1 u + c2 u^2 + c3 u^3, as
/// [`Spline::jet_in`] multiplies them out: value c0 + u (c1 + u (c2 + u c3)); first derivative
/// c1 + u (2 c2 + (3 c3) u); second 2 c2 + (6 c3) u; third 6 c3.
fn coefficients_of(order: usize, [c0, c1, c2, c3]: [f64; 4]) -> [f64; 4] {
    match order {
        0 => [c0, c1, c2, c3],
        1 => [c1, 2.0 * c2, 3.0 * c3, 0.0],
        2 => [2.0 * c2, 6.0 * c3, 0.0, 0.0],
        _ => [6.0 * c3, 0.0, 0.0, 0.0],
    }
}

impl SplineTable {
    /// The table for `slots`: (input slot, spline, derivative order 0 to 3, scale). Every
    /// spline must have the knots `knots`.
    pub fn new(knots: &[f64], slots: &[Read]) -> SplineTable {
        let mut table = SplineTable {
            knots: knots.to_vec(),
            ..SplineTable::default()
        };
        for &(_, spline, _, _) in slots {
            debug_assert_eq!(spline.knots(), knots, "the splines share their knots");
        }
        let (in_quads, in_rows) = layout(slots);
        for &(_, _, order, scale) in &in_rows {
            table.counts[order.min(3)] += 1;
            table.unscaled[order.min(3)] += usize::from(scale == 1.0);
        }
        table.quads = in_quads.each_ref().map(Vec::len);
        for piece in 0..knots.len().saturating_sub(1) {
            let [values, first, second] = &in_quads;
            table
                .values4
                .extend(values.iter().map(|q| Quad::of(q, piece)));
            table
                .first4
                .extend(first.iter().map(|q| Quad::of(q, piece)));
            table
                .second4
                .extend(second.iter().map(|q| Quad::of(q, piece)));
            for read in &in_rows {
                match read.2 {
                    0 => table.values.push(Row::of(read, piece)),
                    1 => table.first.push(Row::of(read, piece)),
                    2 => table.second.push(Row::of(read, piece)),
                    _ => table.third.push(Row::of(read, piece)),
                }
            }
        }
        let pieces = knots.len().saturating_sub(1);
        let stride = stride(pieces);
        table.lanes.knots = knots[..pieces]
            .iter()
            .copied()
            .chain(std::iter::repeat(0.0))
            .take(stride)
            .collect();
        // The spline of each lane group (a spline read twice at one order gets a second group).
        let mut groups: Vec<(&Spline, Reads)> = Vec::new();
        for &(slot, spline, order, scale) in slots {
            let k = order.min(3);
            let group = groups
                .iter()
                .position(|(g, reads)| std::ptr::eq(*g, spline) && reads[k].is_none());
            let group = group.unwrap_or_else(|| {
                groups.push((spline, [None; 4]));
                groups.len() - 1
            });
            groups[group].1[k] = Some((slot, scale));
            table.slot_end = table.slot_end.max(slot + 1);
        }
        // The plain ones first (their columns too), then the others.
        groups.sort_by_key(|(_, reads)| plain(reads).is_none());
        let lanes = &mut table.lanes;
        for (spline, reads) in &groups {
            match plain(reads) {
                Some(slots) => lanes.plain.push(slots),
                None => lanes.reads.push(*reads),
            }
            for i in 0..4 {
                lanes.columns.extend(
                    spline.pieces()[..pieces]
                        .iter()
                        .map(|piece| piece[i])
                        .chain(std::iter::repeat(0.0))
                        .take(stride),
                );
            }
        }
        table
    }

    /// Writes every spline-read slot of `out` at `s` (one knot search for all).
    #[inline(always)]
    pub fn fill(&self, s: f64, out: &mut [f64]) {
        assert!(
            self.slot_end <= out.len(),
            "{} inputs for slots up to {}",
            out.len(),
            self.slot_end
        );
        let piece = interval_counted(&self.knots, s);
        let u = s - self.knots[piece];
        // The rows of order k on this piece: those with scale 1, then the others.
        let rows = |k: usize| {
            let start = piece * self.counts[k];
            let split = start + self.unscaled[k];
            (start..split, split..start + self.counts[k])
        };
        let value = |[c0, c1, c2, c3]: [f64; 4]| c0 + u * (c1 + u * (c2 + u * c3));
        let first = |[c1, d2, d3]: [f64; 3]| c1 + u * (d2 + d3 * u);
        let second = |[d2, d3]: [f64; 2]| d2 + d3 * u;
        let quads = |k: usize| piece * self.quads[k]..(piece + 1) * self.quads[k];
        // SAFETY (each call): every slot is below `slot_end`, checked above.
        unsafe {
            fill_quads(&self.values4[quads(0)], value, out);
            fill_quads(&self.first4[quads(1)], first, out);
            fill_quads(&self.second4[quads(2)], second, out);
            fill_rows(&self.values, rows(0), value, out);
            fill_rows(&self.first, rows(1), first, out);
            fill_rows(&self.second, rows(2), second, out);
            fill_rows(&self.third, rows(3), |[c]: [f64; 1]| c, out);
        }
    }
}

impl SplineTable {
    /// [`SplineTable::fill`] for [`LANES`] points, lane `l` at `s[l]`, into `out[slot][l]`:
    /// every lane's values equal `fill`'s at its s to the bit (each lane performs `fill`'s
    /// operations in its order on the same coefficients).
    // Inlined into the AVX2 copy of `Surface::fill_varying_lanes`, so compiled for it there.
    #[inline(always)]
    pub fn fill_lanes<G: Gather>(&self, s: Lanes, out: &mut [Lanes], gather: G) {
        assert!(
            self.slot_end <= out.len(),
            "{} inputs for slots up to {}",
            out.len(),
            self.slot_end
        );
        let pieces = self.knots.len() - 1;
        let stride = stride(pieces);
        assert_eq!(self.lanes.knots.len(), stride, "the knots as a lane column");
        let at = gather.pieces(&self.knots, s);
        if stride == 4 {
            // (The same fill with the stride a constant, so that the permute's check of the
            // column's length folds away.)
            self.fill_splines(4, gather, at, s, out);
        } else {
            self.fill_splines(stride, gather, at, s, out);
        }
    }

    /// Every spline-read slot for all lanes, `piece` and `u` each lane's: per spline its 4
    /// coefficients at the lanes' pieces, then each order read, with [`SplineTable::fill`]'s
    /// operations in its order.
    #[inline(always)]
    fn fill_splines<G: Gather>(
        &self,
        stride: usize,
        gather: G,
        piece: G::At,
        s: Lanes,
        out: &mut [Lanes],
    ) {
        // SAFETY: the knot column has `stride` values (checked by `fill_lanes`), and the pieces
        // of the table's knots are below `stride`.
        let knot = unsafe { gather.gather(self.lanes.knots.get_unchecked(..stride), piece) };
        let u = &lanewise(|l| s[l] - knot[l]);
        let columns = self.lanes.columns.as_slice();
        let (plain, reads) = (&self.lanes.plain, &self.lanes.reads);
        assert_eq!(
            columns.len(),
            (plain.len() + reads.len()) * 4 * stride,
            "4 columns a spline"
        );
        // The derivatives as `SplineTable::fill` computes them (its coefficients 2 c2, 3 c3,
        // 6 c3 multiplied here), before the scale.
        let value = |(c0, c1, c2, c3): &(Lanes, Lanes, Lanes, Lanes)| {
            lanewise(|l| c0[l] + u[l] * (c1[l] + u[l] * (c2[l] + u[l] * c3[l])))
        };
        let first = |(_, c1, c2, c3): &(Lanes, Lanes, Lanes, Lanes)| {
            lanewise(|l| {
                let (d2, d3) = (2.0 * c2[l], 3.0 * c3[l]);
                c1[l] + u[l] * (d2 + d3 * u[l])
            })
        };
        let second = |(_, _, c2, c3): &(Lanes, Lanes, Lanes, Lanes)| {
            lanewise(|l| {
                let (d2, d3) = (2.0 * c2[l], 6.0 * c3[l]);
                d2 + d3 * u[l]
            })
        };
        let third = |(_, _, _, c3): &(Lanes, Lanes, Lanes, Lanes)| lanewise(|l| 6.0 * c3[l]);
        let mut put = |slot: usize, value: Lanes| {
            // SAFETY: `fill_lanes` checked that every slot is below `out.len()`.
            unsafe { *out.get_unchecked_mut(slot) = value };
        };
        for (j, &[v, d1, d2]) in plain.iter().enumerate() {
            let c = coefficients(columns, stride, gather, piece, j);
            put(v, value(&c));
            put(d1, first(&c));
            put(d2, second(&c));
        }
        let scaled = |scale: f64, value: Lanes| lanewise(|l| scale * value[l]);
        for (j, reads) in reads.iter().enumerate() {
            let c = coefficients(columns, stride, gather, piece, plain.len() + j);
            if let Some((slot, scale)) = reads[0] {
                put(slot, scaled(scale, value(&c)));
            }
            if let Some((slot, scale)) = reads[1] {
                put(slot, scaled(scale, first(&c)));
            }
            if let Some((slot, scale)) = reads[2] {
                put(slot, scaled(scale, second(&c)));
            }
            if let Some((slot, scale)) = reads[3] {
                put(slot, scaled(scale, third(&c)));
            }
        }
    }
}

/// Writes each quad's four values, `derivative` of its coefficients, into its slots.
///
/// # Safety
/// Every quad's slots must be below `out.len()`.
#[inline(always)]
unsafe fn fill_quads<const N: usize>(
    quads: &[Quad<N>],
    derivative: impl Fn([f64; N]) -> f64,
    out: &mut [f64],
) {
    for q in quads {
        let v: [f64; 4] = std::array::from_fn(|j| derivative(q.c.map(|c| c[j])));
        // SAFETY: the caller promises the quad's slots below `out.len()`.
        unsafe { store4(out, q.start, v) };
    }
}

/// Writes `derivative` of each row's coefficients into its slot: the rows of `plain` as they
/// are (scale 1), those of `scaled` times their scale.
///
/// # Safety
/// Every slot of those rows must be below `out.len()`.
#[inline(always)]
unsafe fn fill_rows<const N: usize>(
    rows: &[Row<N>],
    (plain, scaled): (std::ops::Range<usize>, std::ops::Range<usize>),
    derivative: impl Fn([f64; N]) -> f64,
    out: &mut [f64],
) {
    for r in &rows[plain] {
        // SAFETY: the caller promises the slot below `out.len()`.
        unsafe { *out.get_unchecked_mut(r.slot) = derivative(r.c) };
    }
    for r in &rows[scaled] {
        // SAFETY: as above.
        unsafe { *out.get_unchecked_mut(r.slot) = r.scale * derivative(r.c) };
    }
}

/// `out[start..start + 4] = v`, as four consecutive stores.
///
/// # Safety
/// `start + 3` must be below `out.len()`.
#[inline(always)]
unsafe fn store4(out: &mut [f64], start: usize, v: [f64; 4]) {
    for (j, v) in v.into_iter().enumerate() {
        // SAFETY: the caller promises `start + 3` below `out.len()`.
        unsafe { *out.get_unchecked_mut(start + j) = v };
    }
}

/// The 4 coefficients of spline `j` of the lane columns at the lanes' pieces. The caller
/// checked that the columns hold spline j's 4 columns of `stride` values.
// A function, not a closure: the closure was compiled out of line, without AVX2.
#[inline(always)]
fn coefficients<G: Gather>(
    columns: &[f64],
    stride: usize,
    gather: G,
    piece: G::At,
    j: usize,
) -> (Lanes, Lanes, Lanes, Lanes) {
    let column = |i: usize| {
        let start = (4 * j + i) * stride;
        // SAFETY: spline j's 4 columns of `stride` values are in `columns` (the caller's
        // check), and the pieces of the table's knots are below `stride`.
        unsafe { gather.gather(columns.get_unchecked(start..start + stride), piece) }
    };
    (column(0), column(1), column(2), column(3))
}

/// `[f(0), ..., f(LANES - 1)]`, a loop the compiler keeps in one vector register (rather than
/// `std::array::from_fn`, whose closures were not always inlined into the AVX2 copy).
#[inline(always)]
fn lanewise(f: impl Fn(usize) -> f64) -> Lanes {
    let mut lanes = [0.0; LANES];
    for (l, lane) in lanes.iter_mut().enumerate() {
        *lane = f(l);
    }
    lanes
}

/// The values per piece, padded: `pieces` rounded up to a multiple of 4.
fn stride(pieces: usize) -> usize {
    pieces.div_ceil(4).max(1) * 4
}

/// How [`SplineTable::fill_lanes`] finds the lanes' pieces and reads a column of the lane
/// table (one value per piece, padded to a multiple of 4) at them: the same values however it
/// is done.
pub trait Gather: Copy {
    /// The lanes' pieces, as [`Gather::gather`] reads them.
    type At: Copy;
    /// Each lane's piece of `knots` ([`interval`](crate::surface::spline::interval)'s, as
    /// [`intervals_lanes`] counts them).
    fn pieces(self, knots: &[f64], s: Lanes) -> Self::At;
    /// `[column[piece[0]], ..., column[piece[LANES - 1]]]`.
    ///
    /// # Safety
    /// Every piece of `at` must be below `column.len()` (the pieces of a knot table of
    /// `column.len() + 1` knots are).
    unsafe fn gather(self, column: &[f64], at: Self::At) -> Lanes;
}

/// A load per lane, on any CPU.
#[derive(Clone, Copy, Debug, Default)]
pub struct Loads;

impl Gather for Loads {
    type At = [usize; LANES];

    #[inline(always)]
    fn pieces(self, knots: &[f64], s: Lanes) -> [usize; LANES] {
        intervals_lanes(knots, s)
    }

    #[inline(always)]
    unsafe fn gather(self, column: &[f64], piece: [usize; LANES]) -> Lanes {
        let mut lanes = [0.0; LANES];
        for (lane, &p) in lanes.iter_mut().zip(&piece) {
            debug_assert!(p < column.len());
            // SAFETY: the caller promises every piece below `column.len()`.
            *lane = unsafe { *column.get_unchecked(p) };
        }
        lanes
    }
}

/// With at most 4 pieces, one vector load of the column and one AVX2 permute (`vpermd`,
/// each f64 as two 32-bit halves) per four lanes instead of a load per lane; [`Loads`]
/// otherwise.
/// Only for code compiled for AVX2 (hand-written: no crate permutes by a run-time index).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// # Safety
    /// The CPU must run AVX2, and the code calling [`Gather::gather`] be compiled for it.
    #[inline(always)]
    pub unsafe fn new_unchecked() -> Avx2 {
        Avx2(())
    }
}

#[cfg(target_arch = "x86_64")]
const _: () = assert!(
    LANES.is_multiple_of(4),
    "the AVX2 gather works four lanes at a time"
);

/// The lanes' pieces for [`Avx2`]: each piece, and per four lanes the `vpermd` index that
/// moves a column's value at it into its lane.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Avx2Pieces {
    piece: [usize; LANES],
    index: [std::arch::x86_64::__m256i; LANES / 4],
}

#[cfg(target_arch = "x86_64")]
impl Gather for Avx2 {
    type At = Avx2Pieces;

    /// [`intervals_lanes`]'s count in registers of four lanes: per interior knot one compare
    /// of four lanes (`k <= s`, false for NaN) and one subtraction of its all-ones mask.
    #[inline(always)]
    fn pieces(self, knots: &[f64], s: Lanes) -> Avx2Pieces {
        use std::arch::x86_64::*;
        let interior = &knots[1..knots.len() - 1];
        let mut piece = [0usize; LANES];
        // SAFETY: `Avx2` exists only where the CPU runs AVX2 (see `new_unchecked`); the loads
        // and stores are of 4 f64 or i64 in arrays of a multiple of 4.
        unsafe {
            let mut index = [_mm256_setzero_si256(); LANES / 4];
            for (q, index) in index.iter_mut().enumerate() {
                let s = _mm256_loadu_pd(s.as_ptr().add(4 * q));
                let mut count = _mm256_setzero_si256();
                for &k in interior {
                    let at_or_below = _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_set1_pd(k), s);
                    count = _mm256_sub_epi64(count, _mm256_castpd_si256(at_or_below));
                }
                _mm256_storeu_si256(piece.as_mut_ptr().add(4 * q).cast(), count);
                // Each f64 as two 32-bit halves: 2 p in the low one, 2 p + 1 in the high one.
                let low = _mm256_add_epi64(count, count);
                let high = _mm256_slli_epi64::<32>(_mm256_add_epi64(low, _mm256_set1_epi64x(1)));
                *index = _mm256_or_si256(low, high);
            }
            Avx2Pieces { piece, index }
        }
    }

    #[inline(always)]
    unsafe fn gather(self, column: &[f64], at: Avx2Pieces) -> Lanes {
        use std::arch::x86_64::*;
        if column.len() != 4 {
            // SAFETY: the caller's promise, passed on.
            return unsafe { Loads.gather(column, at.piece) };
        }
        // SAFETY: `Avx2` exists only where the CPU runs AVX2 (see `new_unchecked`); the load
        // reads the column's 4 values, and `vpermd` reads only the low 3 bits of each index.
        unsafe {
            let values = _mm256_castpd_si256(_mm256_loadu_pd(column.as_ptr()));
            let mut out = [0.0; LANES];
            for (q, index) in at.index.iter().enumerate() {
                let lanes = _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(values, *index));
                _mm256_storeu_pd(out.as_mut_ptr().add(4 * q), lanes);
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::spline::interval;

    /// Awkward s for `knots`: at, just beside and between the knots, beyond the ends, the
    /// signed zeros, the infinities and NaN.
    fn awkward(knots: &[f64]) -> Vec<f64> {
        let mut s = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            0.0,
            -1e300,
        ];
        for w in knots.windows(2) {
            s.push(0.5 * (w[0] + w[1]));
        }
        for &k in knots {
            s.extend([k, k.next_down(), k.next_up(), k - 0.1, k + 0.1]);
        }
        s
    }

    /// Slots four in a row with scale 1 are filled as quads, and every slot of
    /// [`SplineTable::fill`] equals the scale times the spline's own jet to the bit: a run of
    /// five (a quad and a row), a run broken by a scaled slot (rows only) and one that is not,
    /// a run of eight (two quads), a run of order 3 (rows: no quads for the third
    /// derivative), at awkward s on 2, 5 and 7 knots.
    #[test]
    fn slots_four_in_a_row_are_quads_and_every_slot_is_the_splines_jet() {
        for n in [2, 5, 7] {
            let knots: Vec<f64> = (0..n)
                .map(|i| 0.3 * f64::from(i) + 0.02 * f64::from(i * i))
                .collect();
            let spline = |k: f64| {
                let values: Vec<f64> = knots.iter().map(|s| (k * s).cos() - 0.2 * k * s).collect();
                Spline::new(
                    &knots,
                    &values,
                    crate::surface::spline::EndCondition::Natural,
                )
                .unwrap()
            };
            let splines: Vec<Spline> = (0..8).map(|i| spline(0.4 + 0.3 * f64::from(i))).collect();
            let mut slots: Vec<Read> = Vec::new();
            for (j, spline) in splines.iter().enumerate().take(5) {
                slots.push((10 + j, spline, 0, 1.0));
            }
            for j in 0..4 {
                slots.push((20 + j, &splines[j + 1], 1, if j == 1 { 2.0 } else { 1.0 }));
            }
            for (j, spline) in splines.iter().enumerate() {
                slots.push((37 - j, spline, 2, 1.0));
            }
            for j in 0..4 {
                slots.push((50 + j, &splines[7 - j], 1, 1.0));
            }
            for (j, spline) in splines.iter().enumerate().take(4) {
                slots.push((40 + j, spline, 3, 1.0));
            }
            // Shuffled: the layout sorts by slot.
            slots.swap(0, 7);
            slots.swap(3, 12);
            let table = SplineTable::new(&knots, &slots);
            assert_eq!(table.quads, [1, 1, 2], "{n} knots");
            assert_eq!(table.counts, [1, 4, 0, 4], "{n} knots");
            assert_eq!(table.unscaled, [1, 3, 0, 4], "{n} knots");
            for s in awkward(&knots) {
                let mut got = vec![f64::NAN; 54];
                table.fill(s, &mut got);
                for &(slot, spline, order, scale) in &slots {
                    let want = scale * spline.jet(s)[order];
                    assert_eq!(
                        got[slot].to_bits(),
                        want.to_bits(),
                        "slot {slot} at {s}, {n} knots"
                    );
                }
            }
        }
    }

    /// Each lane's piece and the values gathered at it (a column of distinct values per
    /// piece, and the knots' column) equal `interval`'s piece and the column's value there,
    /// with [`Loads`] and, where the CPU runs AVX2, with [`Avx2`] (its count in registers of
    /// four lanes, its permute with at most 4 pieces, loads beyond), for 2 to 9 knots.
    #[test]
    fn the_gathers_find_intervals_pieces_and_read_the_columns_there() {
        #[cfg(target_arch = "x86_64")]
        let avx2 = std::arch::is_x86_feature_detected!("avx2");
        #[cfg(target_arch = "x86_64")]
        if !avx2 {
            eprintln!("SKIPPED the AVX2 gather: this CPU has no AVX2 (the loads are tested)");
        }
        let mut checked = 0;
        for n in 2..=9 {
            let knots: Vec<f64> = (0..n).map(|i| -0.3 + 0.7 * (i as f64).powf(1.3)).collect();
            let pieces = n - 1;
            let column: Vec<f64> = (0..stride(pieces)).map(|p| 10.0 + p as f64).collect();
            let s = awkward(&knots);
            for i in 0..s.len() {
                let lanes: Lanes = std::array::from_fn(|l| match l {
                    3 => 0.25,
                    l => s[(i + [0, 1, 7, 0, 2, 5, 11, 13][l]) % s.len()],
                });
                let want: [usize; LANES] = lanes.map(|s| interval(&knots, s));
                let at = Loads.pieces(&knots, lanes);
                assert_eq!(at, want, "{n} knots at {lanes:?}");
                let values = want.map(|p| column[p]);
                // SAFETY: the pieces of `knots` are below `column.len()`.
                assert_eq!(unsafe { Loads.gather(&column, at) }, values);
                #[cfg(target_arch = "x86_64")]
                if avx2 {
                    /// # Safety
                    /// The CPU must run AVX2.
                    #[target_feature(enable = "avx2")]
                    unsafe fn in_avx2(knots: &[f64], s: Lanes, column: &[f64]) -> Lanes {
                        // SAFETY: the caller promises AVX2.
                        let gather = unsafe { Avx2::new_unchecked() };
                        // SAFETY: the pieces of `knots` are below `column.len()`.
                        unsafe { gather.gather(column, gather.pieces(knots, s)) }
                    }
                    // SAFETY: AVX2 detected above.
                    let got = unsafe { in_avx2(&knots, lanes, &column) };
                    assert_eq!(got, values, "{n} knots at {lanes:?}, AVX2");
                }
                checked += 1;
            }
        }
        assert!(checked > 8 * 20, "{checked} cases");
    }

    /// `fill_lanes` equals `fill` per lane bit for bit on a table with every kind of read:
    /// splines read at orders 0 to 2 with scale 1 (the plain loop), with another scale, at
    /// order 3, a spline read twice at one order, a lone order, slots in shuffled order; with
    /// [`Loads`] and (where the CPU runs it) [`Avx2`], on 2, 5 (4 pieces, the permute) and 7
    /// knots, at awkward s in every lane.
    #[test]
    fn fill_lanes_equals_fill_for_every_kind_of_read() {
        for n in [2, 5, 7] {
            let knots: Vec<f64> = (0..n)
                .map(|i| 0.4 * f64::from(i) + 0.05 * f64::from(i * i))
                .collect();
            let spline = |k: f64| {
                let values: Vec<f64> = knots.iter().map(|s| (k * s).sin() + 0.3 * k).collect();
                Spline::new(
                    &knots,
                    &values,
                    crate::surface::spline::EndCondition::NotAKnot,
                )
                .unwrap_or_else(|_| {
                    Spline::new(
                        &knots,
                        &values,
                        crate::surface::spline::EndCondition::Natural,
                    )
                    .unwrap()
                })
            };
            let (a, b, c, d) = (spline(1.0), spline(1.7), spline(-0.6), spline(2.3));
            // (slot, spline, order, scale)
            let slots: Vec<(usize, &Spline, usize, f64)> = vec![
                (3, &a, 0, 1.0),
                (0, &a, 1, 1.0),
                (7, &a, 2, 1.0),
                (1, &b, 0, 2.5),
                (9, &b, 1, 2.5),
                (4, &b, 2, 2.5),
                (2, &b, 3, 2.5),
                (5, &c, 3, 1.0),
                (8, &c, 0, 1.0),
                (6, &c, 0, -0.5),
                (10, &d, 1, 1.0),
                (12, &a, 0, 1.0),
            ];
            let table = SplineTable::new(&knots, &slots);
            assert_eq!(
                table.lanes.plain.len(),
                1,
                "a, read at 0, 1, 2 with scale 1"
            );
            let width = 13;
            let s = awkward(&knots);
            for i in 0..s.len() {
                let lanes: Lanes = std::array::from_fn(|l| match l {
                    3 => 0.7,
                    l => s[(i + [0, 3, 11, 0, 1, 6, 9, 14][l]) % s.len()],
                });
                let mut got = vec![[f64::NAN; LANES]; width];
                table.fill_lanes(lanes, &mut got, Loads);
                let mut copies = vec![got.clone()];
                #[cfg(target_arch = "x86_64")]
                if std::arch::is_x86_feature_detected!("avx2") {
                    /// # Safety
                    /// The CPU must run AVX2.
                    #[target_feature(enable = "avx2")]
                    unsafe fn in_avx2(table: &SplineTable, s: Lanes, out: &mut [Lanes]) {
                        // SAFETY: the caller promises AVX2.
                        table.fill_lanes(s, out, unsafe { Avx2::new_unchecked() })
                    }
                    let mut avx2 = vec![[f64::NAN; LANES]; width];
                    // SAFETY: AVX2 detected just above.
                    unsafe { in_avx2(&table, lanes, &mut avx2) };
                    copies.push(avx2);
                }
                for (l, &s) in lanes.iter().enumerate() {
                    let mut scalar = vec![f64::NAN; width];
                    table.fill(s, &mut scalar);
                    // The independent route for the read slots: the splines' own jets.
                    for &(slot, spline, order, scale) in &slots {
                        let want = scale * spline.jet(s)[order];
                        assert_eq!(scalar[slot].to_bits(), want.to_bits(), "slot {slot} at {s}");
                    }
                    for copy in &copies {
                        for (slot, (lanes, want)) in copy.iter().zip(&scalar).enumerate() {
                            assert_eq!(
                                lanes[l].to_bits(),
                                want.to_bits(),
                                "{n} knots, slot {slot}, lane {l} at s = {s}"
                            );
                        }
                    }
                }
            }
        }
    }
}
