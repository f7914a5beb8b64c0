//! Zero-lag low-pass filtering of marker paths: a Butterworth filter run forward and backward
//! (`sosfiltfilt`, SciPy's algorithm with odd padding, from `sci-rs`).
//!
//! Convention (Winter 2009, §3.4, as the gait field reports it): a **2nd-order** Butterworth
//! designed at the cut-off, run twice, is called a **4th-order zero-lag** filter. Each pass
//! attenuates −3 dB at the design cut-off, so the cut-off is the −6 dB point (gain ½) of the
//! result; the magnitude is |H(f)|² = 1 / (1 + (tan(πf/fs) / tan(πfc/fs))⁴) (bilinear design),
//! falling at 80 dB/decade above the cut-off. No cut-off correction for the second pass is
//! applied (Winter's 0.802 factor): the cut-off reported is the one designed.
//!
//! Gaps (`None` samples) are not bridged: each contiguous run is filtered on its own, and runs too
//! short for the filter's edge padding are left out (reported).

use sci_rs::signal::filter::design::{
    DigitalFilter, FilterBandType, FilterOutputType, Sos, butter_dyn,
};
use sci_rs::signal::filter::sosfiltfilt_dyn;
use serde::Serialize;

/// Order of one pass of the design; the zero-lag result is of twice this order.
pub const PASS_ORDER: usize = 2;
/// The field's default cut-off for walking kinematics, Hz (Winter 2009).
pub const DEFAULT_CUTOFF_HZ: f64 = 6.0;

/// The filter applied to the markers, as reported in `trial.json` (`filter`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Filter {
    /// `butterworth-zero-lag` (forward–backward).
    pub kind: String,
    /// Effective order of the zero-lag filter (4: a 2nd-order design run twice).
    pub order: usize,
    /// Design cut-off, Hz (the −6 dB point of the zero-lag filter).
    pub cutoff_hz: f64,
}

/// A zero-lag Butterworth low-pass at a sampling rate.
#[derive(Debug, Clone)]
pub struct LowPass {
    sections: Vec<Sos<f64>>,
    /// What is applied, for the output.
    pub filter: Filter,
}

/// One contiguous run left out because it is too short to filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShortRun {
    /// First sample of the run.
    pub start: usize,
    /// Number of samples.
    pub len: usize,
}

impl LowPass {
    /// The filter at `cutoff_hz` for samples at `rate_hz`; the reason string if the cut-off is
    /// not in (0, rate/2).
    pub fn new(cutoff_hz: f64, rate_hz: f64) -> Result<LowPass, String> {
        let nyquist = rate_hz / 2.0;
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < nyquist) {
            return Err(format!(
                "cut-off {cutoff_hz} Hz must be in (0, {nyquist}) Hz (half the marker rate {rate_hz} Hz)"
            ));
        }
        let design = butter_dyn(
            PASS_ORDER,
            vec![cutoff_hz],
            Some(FilterBandType::Lowpass),
            Some(false),
            Some(FilterOutputType::Sos),
            Some(rate_hz),
        );
        let DigitalFilter::Sos(sos) = design else {
            unreachable!("butter_dyn returns the SOS form that was asked for");
        };
        Ok(LowPass {
            sections: sos.sos,
            filter: Filter {
                kind: "butterworth-zero-lag".into(),
                order: 2 * PASS_ORDER,
                cutoff_hz,
            },
        })
    }

    /// Shortest run that can be filtered: `sosfiltfilt` pads each end with 3 × (2 × sections + 1)
    /// samples (SciPy's default) and needs more samples than that.
    pub fn min_run(&self) -> usize {
        3 * (2 * self.sections.len() + 1) + 1
    }

    /// A run without gaps, filtered forward and backward; `None` if shorter than
    /// [`LowPass::min_run`].
    pub fn run(&self, samples: &[f64]) -> Option<Vec<f64>> {
        (samples.len() >= self.min_run()).then(|| sosfiltfilt_dyn(samples.iter(), &self.sections))
    }

    /// A signal with gaps: each contiguous run filtered separately; runs too short are `None` in
    /// the result and listed.
    pub fn with_gaps(&self, samples: &[Option<f64>]) -> (Vec<Option<f64>>, Vec<ShortRun>) {
        let mut out = vec![None; samples.len()];
        let mut short = Vec::new();
        for (start, end) in runs(samples) {
            let values: Vec<f64> = samples[start..end].iter().flatten().copied().collect();
            match self.run(&values) {
                Some(filtered) => {
                    for (o, v) in out[start..end].iter_mut().zip(filtered) {
                        *o = Some(v);
                    }
                }
                None => short.push(ShortRun {
                    start,
                    len: end - start,
                }),
            }
        }
        (out, short)
    }

    /// A 3-D path with gaps, each coordinate filtered over the same runs.
    pub fn path(&self, path: &[Option<[f64; 3]>]) -> (Vec<Option<[f64; 3]>>, Vec<ShortRun>) {
        let axis =
            |k: usize| -> Vec<Option<f64>> { path.iter().map(|p| p.map(|p| p[k])).collect() };
        let (x, short) = self.with_gaps(&axis(0));
        let (y, _) = self.with_gaps(&axis(1));
        let (z, _) = self.with_gaps(&axis(2));
        let joined = (0..path.len())
            .map(|i| Some([x[i]?, y[i]?, z[i]?]))
            .collect();
        (joined, short)
    }
}

/// The contiguous runs of `Some` samples, as `[start, end)`.
pub fn runs<T>(samples: &[Option<T>]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, s) in samples.iter().enumerate() {
        match (s.is_some(), start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                out.push((a, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push((a, samples.len()));
    }
    out
}
