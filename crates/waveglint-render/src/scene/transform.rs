//! The operations of a `<transform>` element, each as a 4×4 matrix.
//!
//! The XML parser composes them in the order written, each new operation
//! left-multiplying what came before (`M = op · M`), as Mitsuba 3 does. The
//! builders that can fail return a plain `String` so that they can be tested
//! on their own; the parser turns it into an error located in the scene file.

use glam::{DMat3, DMat4, DVec3};

/// Below this length an axis or a cross product counts as zero: the inputs
/// are directions typed into a scene file, so anything this short is a
/// mistake rather than a deliberately tiny vector.
const DEGENERATE: f64 = 1e-12;

/// Whether `v` is too short (or not finite) to give a direction.
fn is_degenerate(v: DVec3) -> bool {
    let length = v.length();
    !length.is_finite() || length <= DEGENERATE
}

/// A translation by `offset`.
pub fn translate(offset: DVec3) -> DMat4 {
    DMat4::from_translation(offset)
}

/// A right-handed rotation by `angle_deg` degrees about `axis` (normalised
/// here, so any non-zero length works).
pub fn rotate(axis: DVec3, angle_deg: f64) -> Result<DMat4, String> {
    if is_degenerate(axis) {
        return Err(format!(
            "rotation axis ({}, {}, {}) has no direction",
            axis.x, axis.y, axis.z
        ));
    }
    Ok(DMat4::from_axis_angle(
        axis.normalize(),
        angle_deg.to_radians(),
    ))
}

/// A scaling by `factors` along x, y and z.
pub fn scale(factors: DVec3) -> DMat4 {
    DMat4::from_scale(factors)
}

/// A matrix from its entries in row-major order, as written in a scene file:
/// 16 numbers for a full 4×4 matrix or 9 for a 3×3 linear part.
pub fn matrix(row_major: &[f64]) -> Result<DMat4, String> {
    match row_major.len() {
        // glam takes columns, so read the rows in and transpose.
        16 => Ok(DMat4::from_cols_slice(row_major).transpose()),
        9 => Ok(DMat4::from_mat3(
            DMat3::from_cols_slice(row_major).transpose(),
        )),
        n => Err(format!("a matrix needs 16 or 9 numbers, found {n}")),
    }
}

/// The camera-to-world matrix of Mitsuba 3's `look_at`: it maps +z to the
/// direction from `origin` to `target`, +y to `up` made orthogonal to it, +x
/// to their "left" and the origin to `origin`. An `up` that is zero (or not
/// given) is chosen as Mitsuba does, the first vector of the Frisvad/Duff
/// basis of the viewing direction. Fails when `origin` equals `target` or
/// `up` is parallel to the viewing direction.
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Result<DMat4, String> {
    let forward = target - origin;
    if is_degenerate(forward) {
        return Err("lookat: origin and target coincide".to_owned());
    }
    let dir = forward.normalize();
    let up = if up == DVec3::ZERO {
        dir.any_orthonormal_pair().0
    } else if is_degenerate(up) {
        return Err("lookat: up vector is zero".to_owned());
    } else {
        up
    };
    let left = up.normalize().cross(dir);
    // |left| is the sine of the angle between up and dir, so this rejects
    // only (nearly) exact parallels, not merely steep views.
    if left.length().is_nan() || left.length() <= 1e-9 {
        return Err(format!(
            "lookat: up vector ({}, {}, {}) is parallel to the viewing direction",
            up.x, up.y, up.z
        ));
    }
    let left = left.normalize();
    let new_up = dir.cross(left);
    Ok(DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        origin.extend(1.0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrix_is_row_major() {
        let m = matrix(&[
            1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 0.0, 0.0, 0.0, 1.0,
        ])
        .unwrap();
        // Row 0 is (1, 2, 3, 4): the translation sits in column 3.
        assert_eq!(m.w_axis.x, 4.0);
        assert_eq!(m.y_axis.x, 2.0);
        let m3 = matrix(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]).unwrap();
        assert_eq!(m3.y_axis.x, 2.0);
        assert_eq!(m3.w_axis, glam::DVec4::W);
        assert!(matrix(&[1.0; 4]).is_err());
    }

    #[test]
    fn look_at_rejects_degenerate_input() {
        assert!(look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_err());
        assert!(look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y).is_err());
        // No up: Mitsuba's choice, orthogonal to the view.
        let m = look_at(DVec3::ZERO, DVec3::Z, DVec3::ZERO).unwrap();
        assert!(m.y_axis.truncate().dot(DVec3::Z).abs() < 1e-12);
        assert!(rotate(DVec3::ZERO, 10.0).is_err());
    }
}
