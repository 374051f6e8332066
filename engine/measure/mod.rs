//! Measuring: image error metrics, plots, CPU ground truths and the checks that tests and
//! reports share.

pub mod bicubic;
pub mod filter_range;
pub mod lod_check;
pub mod metrics;
pub mod normal_truth;
pub mod plot;
pub mod screenshot;
pub mod stats;
