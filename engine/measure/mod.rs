//! Measuring: image error metrics, plots, CPU ground truths and the checks that tests and
//! reports share. [`metrics`] (FLIP, PSNR) and [`plot`] need the `report` feature (on by
//! default), which brings in NVIDIA's C++ FLIP and plotters.

pub mod lod_check;
#[cfg(feature = "report")]
pub mod metrics;
pub mod normal_truth;
#[cfg(feature = "report")]
pub mod plot;
