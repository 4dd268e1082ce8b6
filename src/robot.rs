//! The GoFa CRB 15000-5/0.95's arm: forward kinematics from ROS-Industrial's joint origins, a
//! numerical inverse (damped least squares on the geometric Jacobian) within the joint limits,
//! and the links as capsules fitted to the model's collision meshes.
//! The wrist is not spherical (J6 sits 80 mm off the J4 axis), so there is no closed form.
//!
//! Frames: the robot's base frame (mm); the tool frame is `tool0` (the flange, z out of it)
//! followed by the TCP offset along z. Joint angles in degrees at the interface.

use glam::{DQuat, DVec3};

use crate::kinematics::Frame;

/// Joint origins relative to the previous joint (mm) and the joint axes, J1..J6.
const ORIGINS: [[f64; 3]; 6] = [
    [0.0, 0.0, 265.0],
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 444.0],
    [0.0, 0.0, 110.0],
    [470.0, 0.0, 0.0],
    [101.0, 0.0, 80.0],
];
const AXES: [DVec3; 6] = [DVec3::Z, DVec3::Y, DVec3::Y, DVec3::X, DVec3::Y, DVec3::X];
/// Joint limits (degrees), ROS-Industrial's CRB 15000-5/0.95.
pub const LIMITS: [[f64; 2]; 6] =
    [[-180.0, 180.0], [-180.0, 180.0], [-225.0, 85.0], [-180.0, 180.0], [-180.0, 180.0], [-180.0, 180.0]];

/// The pose of each joint frame (after its rotation) and of the TCP, for joints `q` (radians).
fn chain(q: &[f64; 6], tcp_length: f64) -> ([Frame; 6], Frame) {
    let mut f = Frame::IDENTITY;
    let mut joints = [Frame::IDENTITY; 6];
    for k in 0..6 {
        let (s, c) = (libm::sin(q[k] * 0.5), libm::cos(q[k] * 0.5));
        let a = AXES[k];
        let local = Frame {
            rotation: DQuat::from_xyzw(a.x * s, a.y * s, a.z * s, c),
            translation: DVec3::from(ORIGINS[k]),
        };
        f = f.then_local(&local);
        joints[k] = f;
    }
    // tool0 is the flange turned +90° about y: its z is the flange's outward x.
    let (s, c) = (libm::sin(std::f64::consts::FRAC_PI_4), libm::cos(std::f64::consts::FRAC_PI_4));
    let tool0 = f.then_local(&Frame { rotation: DQuat::from_xyzw(0.0, s, 0.0, c), translation: DVec3::ZERO });
    let tcp =
        tool0.then_local(&Frame { rotation: DQuat::IDENTITY, translation: DVec3::new(0.0, 0.0, tcp_length) });
    (joints, tcp)
}

/// The TCP frame in the robot's base frame for joint angles `deg`.
#[must_use]
pub fn forward(deg: &[f64; 6], tcp_length: f64) -> Frame {
    chain(&deg.map(f64::to_radians), tcp_length).1
}

/// Solves the joint angles (degrees) that put the TCP at `target` (base frame), starting from
/// `seed`; `None` when no solution within the limits is found (0.05 mm, 0.05°).
#[must_use]
pub fn inverse(target: &Frame, tcp_length: f64, seed: &[f64; 6]) -> Option<[f64; 6]> {
    let lo = LIMITS.map(|l| l[0].to_radians());
    let hi = LIMITS.map(|l| l[1].to_radians());
    let mut q = seed.map(f64::to_radians);
    let lambda2 = 25.0; // damping² (mm²): keeps steps sane near singularities
    for _ in 0..200 {
        let (joints, tcp) = chain(&q, tcp_length);
        let dp = target.translation - tcp.translation;
        let dr = target.rotation * tcp.rotation.inverse();
        let dr = if dr.w < 0.0 { -dr } else { dr };
        // The rotation vector of dr (libm's atan2 keeps native and wasm32 identical).
        let v = DVec3::new(dr.x, dr.y, dr.z);
        let angle = 2.0 * libm::atan2(v.length(), dr.w);
        let dw = v.normalize_or_zero() * angle;
        if dp.length() < 0.05 && angle < 0.05f64.to_radians() {
            return Some(q.map(f64::to_degrees));
        }
        // Geometric Jacobian; rotation rows weighted by 500 mm so both errors count alike.
        let w = 500.0;
        let mut jac = [[0.0f64; 6]; 6];
        for k in 0..6 {
            let z = joints[k].vector(AXES[k]);
            let v = z.cross(tcp.translation - joints[k].translation);
            jac[0][k] = v.x;
            jac[1][k] = v.y;
            jac[2][k] = v.z;
            jac[3][k] = z.x * w;
            jac[4][k] = z.y * w;
            jac[5][k] = z.z * w;
        }
        let e = [dp.x, dp.y, dp.z, dw.x * w, dw.y * w, dw.z * w];
        // Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e
        let mut a = [[0.0f64; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                a[i][j] =
                    (0..6).map(|k| jac[i][k] * jac[j][k]).sum::<f64>() + if i == j { lambda2 } else { 0.0 };
            }
        }
        let y = solve_linear(a, e)?;
        for k in 0..6 {
            let step: f64 = (0..6).map(|i| jac[i][k] * y[i]).sum();
            q[k] = (q[k] + step.clamp(-0.3, 0.3)).clamp(lo[k], hi[k]);
        }
    }
    None
}

/// [`inverse`] from `seed` (continuity with the previous pose), else from a few starting
/// configurations around `home`: J1 turned towards the target, the wrist flipped either way.
#[must_use]
pub fn solve(target: &Frame, tcp_length: f64, seed: &[f64; 6], home: &[f64; 6]) -> Option<[f64; 6]> {
    let p = target.translation;
    let towards = libm::atan2(p.y, p.x).to_degrees();
    let mut starts = vec![*seed, *home];
    for (j4, j5, j6) in
        [(0.0, 60.0, 0.0), (90.0, 60.0, -90.0), (-90.0, 60.0, 90.0), (180.0, -60.0, 180.0), (0.0, -60.0, 0.0)]
    {
        starts.push([towards, home[1], home[2], j4, j5, j6]);
    }
    starts.iter().find_map(|s| inverse(target, tcp_length, s))
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting.
fn solve_linear(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> Option<[f64; 6]> {
    for c in 0..6 {
        let p = (c..6).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-12 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c];
        for r in c + 1..6 {
            let f = a[r][c] / pivot[c];
            for (x, p) in a[r].iter_mut().zip(pivot).skip(c) {
                *x -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 6];
    for r in (0..6).rev() {
        x[r] = (b[r] - (r + 1..6).map(|k| a[r][k] * x[k]).sum::<f64>()) / a[r][r];
    }
    Some(x)
}

/// A capsule: every point within `radius` of the segment `a`–`b` (mm, in its link's frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// One end of the axis.
    pub a: DVec3,
    /// The other end.
    pub b: DVec3,
    /// Radius (mm).
    pub radius: f64,
}

/// The CRB 15000-5/0.95's links as capsules, each in its link's frame (`base_link` in the base
/// frame, `link_k` in joint k's frame after its rotation): fitted to ROS-Industrial's collision
/// meshes, one capsule per link, of least volume along a coordinate axis through the mesh, then
/// rounded up to 0.1 mm. Each holds every triangle of its mesh (a test reads the meshes). The
/// `link_6` one is a ball about the flange housing (a 52.5 mm disc 32.6 mm deep behind the
/// flange face). Conservative: the elbow (`link_3`) and wrist (`link_5`) capsules are 115 and
/// 112 mm in radius (the meshes' long triangles leave a split into two capsules no smaller).
pub const LINKS: [(&str, Capsule); 7] = [
    (
        "base_link",
        Capsule { a: DVec3::new(-13.1, 0.0, 34.9), b: DVec3::new(-13.1, 0.0, 85.8), radius: 127.1 },
    ),
    ("link_1", Capsule { a: DVec3::new(-1.1, -60.7, -21.4), b: DVec3::new(-1.1, 75.1, -21.4), radius: 88.5 }),
    ("link_2", Capsule { a: DVec3::new(0.0, -122.7, -3.7), b: DVec3::new(0.0, -122.7, 447.2), radius: 73.4 }),
    ("link_3", Capsule { a: DVec3::new(0.4, 9.4, 2.2), b: DVec3::new(0.4, 9.4, 103.5), radius: 115.2 }),
    ("link_4", Capsule { a: DVec3::new(109.3, 34.1, 0.0), b: DVec3::new(468.6, 34.1, 0.0), radius: 87.9 }),
    ("link_5", Capsule { a: DVec3::new(-23.9, -5.6, 13.1), b: DVec3::new(-23.9, -5.6, 71.8), radius: 112.2 }),
    ("link_6", Capsule { a: DVec3::new(-32.5, 0.0, 0.0), b: DVec3::new(-32.5, 0.0, 0.0), radius: 52.6 }),
];

/// The frame of each of [`LINKS`] in the robot's base frame, for joint angles `deg`.
#[must_use]
pub fn link_frames(deg: &[f64; 6]) -> [Frame; 7] {
    let (joints, _) = chain(&deg.map(f64::to_radians), 0.0);
    let mut out = [Frame::IDENTITY; 7];
    out[1..].copy_from_slice(&joints);
    out
}

/// The moving link (`link_2` … `link_6`: the base and shoulder stand on the bench) that comes
/// lowest in the frame `base` places the robot in, and the height of its lowest point (mm).
#[must_use]
pub fn lowest_link(base: &Frame, deg: &[f64; 6]) -> (&'static str, f64) {
    let frames = link_frames(deg);
    let mut low = ("link_2", f64::INFINITY);
    for ((name, c), f) in LINKS.iter().zip(&frames).skip(2) {
        let at = base.then_local(f);
        let z = at.point(c.a).z.min(at.point(c.b).z) - c.radius;
        if z < low.1 {
            low = (name, z);
        }
    }
    low
}

/// RAPID's confdata `[cf1, cf4, cf6, cfx]` for joint angles (degrees): the quadrants of J1, J4
/// and J6, and the arm configuration bits (J5 flipped: 1; J3 behind the J2 line: 2).
#[must_use]
pub fn confdata(q: &[f64; 6]) -> [i32; 4] {
    let quadrant = |a: f64| libm::floor(a / 90.0) as i32;
    let cfx = i32::from(q[4] < 0.0) + 2 * i32::from(q[2] < -90.0);
    [quadrant(q[0]), quadrant(q[3]), quadrant(q[5]), cfx]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_zero_pose_matches_the_joint_origins() {
        let f = forward(&[0.0; 6], 0.0);
        // Flange: J6 origin at x = 470 + 101, z = 265 + 444 + 110 + 80, tool z along +x.
        assert!((f.translation - DVec3::new(571.0, 0.0, 899.0)).length() < 1e-9);
        assert!((f.vector(DVec3::Z) - DVec3::X).length() < 1e-9);
    }

    #[test]
    fn inverse_recovers_forward_poses() {
        for q in [
            [10.0, 20.0, -30.0, 40.0, 50.0, 60.0],
            [-60.0, 35.0, 10.0, -20.0, 70.0, -90.0],
            [120.0, -10.0, -60.0, 5.0, -45.0, 30.0],
        ] {
            let target = forward(&q, 130.0);
            let sol = inverse(&target, 130.0, &[0.0, -20.0, 20.0, 0.0, 90.0, 0.0]).expect("reachable");
            let got = forward(&sol, 130.0);
            assert!((got.translation - target.translation).length() < 0.1);
            assert!(got.rotation.angle_between(target.rotation) < 0.1f64.to_radians());
        }
        // Two metres away is beyond any configuration.
        let far = Frame { rotation: DQuat::IDENTITY, translation: DVec3::new(2000.0, 0.0, 300.0) };
        assert!(inverse(&far, 130.0, &[0.0; 6]).is_none());
    }
}
