//! The shader lab's verdict: how close a student's image is to a built-in target's, on the
//! same scene at the same size. It counts on the pixels the target covers: the share within
//! one 8-bit code in every channel, the largest difference, and the pixels whose coverage
//! differs (one draws the mesh there, the other the background). "Matches" is a share at
//! or above the threshold and a coverage mismatch of at most [`COVERAGE_TOLERANCE`] of the
//! target's pixels.

use crate::image::Rgb8Image;

/// The share of covered pixels within 1 code that "matches" asks for by default.
pub const DEFAULT_THRESHOLD: f64 = 0.99;

/// The share of the target's covered pixels whose coverage may differ in a match (a
/// student's `gl_Position` written in another order can move a silhouette pixel).
pub const COVERAGE_TOLERANCE: f64 = 0.001;

/// The figures of one comparison.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// Pixels the target covers.
    pub target_covered: usize,
    /// Pixels both cover.
    pub covered_by_both: usize,
    /// Of the pixels both cover, how many are within 1 code in every channel.
    pub within_one: usize,
    /// The largest difference in any channel on a pixel both cover.
    pub max_difference: u8,
    /// Pixels exactly one of the two covers.
    pub coverage_mismatch: usize,
    /// The threshold the verdict was judged with.
    pub threshold: f64,
}

impl Verdict {
    /// Compares `test` with `target` (images of the same size, with their coverage).
    #[must_use]
    pub fn new(
        target: &Rgb8Image,
        target_coverage: &[bool],
        test: &Rgb8Image,
        test_coverage: &[bool],
        threshold: f64,
    ) -> Self {
        let mut verdict = Self {
            target_covered: 0,
            covered_by_both: 0,
            within_one: 0,
            max_difference: 0,
            coverage_mismatch: 0,
            threshold,
        };
        let same_size = target.width == test.width && target.height == test.height;
        let pixels = target_coverage.iter().zip(test_coverage).zip(
            target
                .pixels
                .chunks_exact(3)
                .zip(test.pixels.chunks_exact(3)),
        );
        for ((&a, &b), (pa, pb)) in pixels {
            verdict.target_covered += usize::from(a);
            if a != b {
                verdict.coverage_mismatch += 1;
                continue;
            }
            if !a {
                continue;
            }
            let diff = (0..3).map(|k| pa[k].abs_diff(pb[k])).max().unwrap_or(0);
            verdict.covered_by_both += 1;
            verdict.within_one += usize::from(diff <= 1);
            verdict.max_difference = verdict.max_difference.max(diff);
        }
        if !same_size {
            // Nothing lines up: every target pixel counts as mismatched.
            verdict.coverage_mismatch = verdict.target_covered.max(1);
        }
        verdict
    }

    /// The share of pixels both cover that are within 1 code (0 when none are covered).
    #[must_use]
    pub fn share_within_one(&self) -> f64 {
        if self.covered_by_both == 0 {
            return 0.0;
        }
        self.within_one as f64 / self.covered_by_both as f64
    }

    /// The coverage mismatch as a share of the target's covered pixels.
    #[must_use]
    pub fn coverage_mismatch_share(&self) -> f64 {
        self.coverage_mismatch as f64 / self.target_covered.max(1) as f64
    }

    /// Whether the test matches the target: enough pixels within 1 code, the same
    /// silhouette (within [`COVERAGE_TOLERANCE`]), and something covered at all.
    #[must_use]
    pub fn matches(&self) -> bool {
        self.covered_by_both > 0
            && self.share_within_one() >= self.threshold
            && self.coverage_mismatch_share() <= COVERAGE_TOLERANCE
    }

    /// One line for a caption or a terminal: "matches: 99.8% within 1 code, ...".
    #[must_use]
    pub fn summary(&self) -> String {
        format!(
            "{}: {:.1}% of covered pixels within 1 code, largest difference {}, {} pixels of coverage mismatch",
            if self.matches() {
                "matches"
            } else {
                "does not match"
            },
            100.0 * self.share_within_one(),
            self.max_difference,
            self.coverage_mismatch
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: &[[u8; 3]]) -> Rgb8Image {
        Rgb8Image {
            width: pixels.len() as u32,
            height: 1,
            pixels: pixels.iter().flatten().copied().collect(),
        }
    }

    #[test]
    fn identical_images_match_and_one_code_is_within() {
        let a = image(&[[10, 20, 30], [200, 200, 200], [0, 0, 0]]);
        let b = image(&[[11, 20, 29], [200, 200, 200], [90, 90, 90]]);
        let coverage = [true, true, false];
        let v = Verdict::new(&a, &coverage, &b, &coverage, DEFAULT_THRESHOLD);
        assert_eq!(v.covered_by_both, 2);
        assert_eq!(v.within_one, 2);
        assert_eq!(v.max_difference, 1, "the uncovered pixel does not count");
        assert!(v.matches());
        assert!(v.summary().starts_with("matches"));
    }

    #[test]
    fn two_codes_or_a_moved_silhouette_do_not_match() {
        let a = image(&[[10, 20, 30], [200, 200, 200]]);
        let b = image(&[[12, 20, 30], [200, 200, 200]]);
        let both = [true, true];
        let v = Verdict::new(&a, &both, &b, &both, DEFAULT_THRESHOLD);
        assert_eq!(v.max_difference, 2);
        assert!((v.share_within_one() - 0.5).abs() < 1e-12);
        assert!(!v.matches());
        let v = Verdict::new(&a, &both, &a, &[true, false], DEFAULT_THRESHOLD);
        assert_eq!(v.coverage_mismatch, 1);
        assert!(!v.matches(), "half the silhouette moved");
        assert!(v.summary().starts_with("does not match"));
    }

    #[test]
    fn nothing_covered_never_matches() {
        let a = image(&[[0, 0, 0]]);
        let v = Verdict::new(&a, &[false], &a, &[false], DEFAULT_THRESHOLD);
        assert!(!v.matches());
    }

    #[test]
    fn images_of_different_sizes_never_match() {
        let a = image(&[[0, 0, 0], [0, 0, 0]]);
        let b = image(&[[0, 0, 0]]);
        let v = Verdict::new(&a, &[true, true], &b, &[true], DEFAULT_THRESHOLD);
        assert!(!v.matches());
    }
}
