//! Helpers shared by the renderer's integration tests.
#![allow(dead_code)]

pub mod chi2;
pub mod images;
