//! Measuring: image error metrics, plots, CPU ground truths and the checks that tests and
//! reports share. [`metrics`] (FLIP, PSNR), [`plot`], [`screenshot`] and [`filter_range`] need
//! the `report` feature (on by default), which brings in NVIDIA's C++ FLIP and plotters.

pub mod bicubic;
#[cfg(feature = "report")]
pub mod filter_range;
pub mod lod_check;
#[cfg(feature = "report")]
pub mod metrics;
pub mod normal_truth;
#[cfg(feature = "report")]
pub mod plot;
pub mod relief_truth;
pub mod rng;
#[cfg(feature = "report")]
pub mod screenshot;
pub mod stats;
