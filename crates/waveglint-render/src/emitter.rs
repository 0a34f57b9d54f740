//! The `point` emitter.

use glam::DVec3;

/// An isotropic point light: radiant intensity I (per colour channel, in
/// W/sr) at `position`, so the irradiance at distance r facing it is I/r².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: DVec3,
    pub intensity: DVec3,
}
