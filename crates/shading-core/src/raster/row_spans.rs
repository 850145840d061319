//! A triangle's row spans stepped from one row to the next: the spans
//! [`TriangleSetup::row_span`] finds with an integer division per edge and row, found
//! here with the divisions' quotients and remainders carried down from the row above
//! (additions and a compare per edge and row; one division per edge for the first row).
//! The coverage pass asks for every row of every triangle.

use crate::raster::setup::TriangleSetup;

/// The spans of a triangle's rows from a first row down, row by row: for row `y`,
/// `Some((x0, x1, e))`, its covered pixels `x0..=x1` and the edge functions at `x0`, or
/// `None` where it covers none; the same values as [`TriangleSetup::row_span`].
pub(super) struct RowSpans {
    /// The triangle's first column, and its last counted from it.
    min_x: u32,
    last: i64,
    /// The edge functions at the centre of pixel (`min_x`, `y`), without their biases.
    e: [i64; 3],
    /// How much each edge function grows from one pixel to the next along a row, and
    /// from one row to the next.
    step_x: [i64; 3],
    step_y: [i64; 3],
    /// Per edge, `floor((e + bias) / |step_x|)` at (`min_x`, `y`) and its remainder in
    /// `0..|step_x|`: for an edge that grows along the row (`step_x > 0`), `-quotient` is the
    /// first step where it holds; for one that shrinks, `quotient` is the last (negative:
    /// none). For an edge constant along the row (`step_x == 0`) the quotient is the edge
    /// function plus its bias itself, and holds where it is not negative.
    quotient: [i64; 3],
    remainder: [i64; 3],
    /// `floor(step_y / |step_x|)` and its remainder, what a row adds to the two above.
    quotient_step: [i64; 3],
    remainder_step: [i64; 3],
}

impl RowSpans {
    /// The spans of `s`'s rows from row `y` down.
    pub(super) fn new(s: &TriangleSetup, y: u32) -> Self {
        let e = s.edges_at(s.min_x, y);
        let bias = s.biases();
        let step_x = s.edge_steps();
        let step_y = s.edge_row_steps();
        let mut spans = Self {
            min_x: s.min_x,
            last: i64::from(s.max_x - s.min_x),
            e,
            step_x,
            step_y,
            quotient: [0; 3],
            remainder: [0; 3],
            quotient_step: [0; 3],
            remainder_step: [0; 3],
        };
        for k in 0..3 {
            // A divisor of 1 for a constant edge: its quotient is its value, never a
            // remainder.
            let divisor = step_x[k].abs().max(1);
            let a = e[k] + bias[k];
            spans.quotient[k] = a.div_euclid(divisor);
            spans.remainder[k] = a.rem_euclid(divisor);
            spans.quotient_step[k] = step_y[k].div_euclid(divisor);
            spans.remainder_step[k] = step_y[k].rem_euclid(divisor);
        }
        spans
    }

    /// The span of the next row (the first call's: row `y` of [`RowSpans::new`]), then a
    /// step down to the row below.
    #[inline]
    pub(super) fn next_row(&mut self) -> Option<(u32, u32, [i64; 3])> {
        let (mut first, mut end) = (0i64, self.last);
        let mut outside = false;
        for k in 0..3 {
            let (d, q) = (self.step_x[k], self.quotient[k]);
            if d > 0 {
                // Growing: from the first step where it holds (`e + bias + k d >= 0`).
                first = first.max(-q);
            } else {
                // Shrinking or constant: none where it is already outside, and a
                // shrinking one up to its last step.
                outside |= q < 0;
                if d < 0 {
                    end = end.min(q);
                }
            }
        }
        let span = (!outside && first <= end).then(|| {
            let at_first = [0, 1, 2].map(|k| self.e[k] + first * self.step_x[k]);
            (self.min_x + first as u32, self.min_x + end as u32, at_first)
        });
        self.step_down();
        span
    }

    /// The edge functions and the quotients moved one row down.
    #[inline]
    fn step_down(&mut self) {
        for k in 0..3 {
            self.e[k] += self.step_y[k];
            let divisor = self.step_x[k].abs().max(1);
            let r = self.remainder[k] + self.remainder_step[k];
            let carry = i64::from(r >= divisor);
            self.quotient[k] += self.quotient_step[k] + carry;
            self.remainder[k] = r - carry * divisor;
        }
    }
}
