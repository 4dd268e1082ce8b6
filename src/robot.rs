//! The GoFa CRB 15000-5/0.95's arm: forward kinematics from ROS-Industrial's joint origins, a
//! numerical inverse (damped least squares on the geometric Jacobian) within the joint limits,
//! and the links as convex shapes fitted to the model's collision meshes.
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
    inverse_within(target, tcp_length, seed, 200)
}

/// [`inverse`] giving up after `iterations` steps (a seed far from any solution rarely converges
/// late).
#[must_use]
pub fn inverse_within(
    target: &Frame,
    tcp_length: f64,
    seed: &[f64; 6],
    iterations: usize,
) -> Option<[f64; 6]> {
    let lo = LIMITS.map(|l| l[0].to_radians());
    let hi = LIMITS.map(|l| l[1].to_radians());
    let mut q = seed.map(f64::to_radians);
    let lambda2 = 25.0; // damping² (mm²): keeps steps sane near singularities
    for _ in 0..iterations {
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
        let jac = jacobian(&joints, &tcp);
        let w = ROTATION_WEIGHT;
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

/// The length (mm) that turns the Jacobian's rotation rows into the units of its translation
/// rows, so that a TCP turn of 1 rad counts as a move of 500 mm.
pub const ROTATION_WEIGHT: f64 = 500.0;

/// The geometric Jacobian at the joint frames and TCP of [`chain`]: rows x, y, z (mm/rad) then
/// the rotation rows times [`ROTATION_WEIGHT`], one column per joint.
fn jacobian(joints: &[Frame; 6], tcp: &Frame) -> [[f64; 6]; 6] {
    let w = ROTATION_WEIGHT;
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
    jac
}

/// The smallest singular value of the weighted Jacobian at joints `deg` (mm/rad): how fast the
/// TCP moves, at the least, per radian of joint motion in its worst direction. Zero at a
/// singularity; a small value means a short Cartesian move asks large joint steps.
#[must_use]
pub fn dexterity(deg: &[f64; 6], tcp_length: f64) -> f64 {
    let (joints, tcp) = chain(&deg.map(f64::to_radians), tcp_length);
    let jac = jacobian(&joints, &tcp);
    // JᵀJ's eigenvalues by cyclic Jacobi rotations (symmetric 6 × 6).
    let mut a = [[0.0f64; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            a[i][j] = (0..6).map(|k| jac[k][i] * jac[k][j]).sum();
        }
    }
    for _ in 0..30 {
        let off: f64 = (0..6)
            .flat_map(|i| (0..6).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off < 1e-18 * (0..6).map(|i| a[i][i] * a[i][i]).sum::<f64>() {
            break;
        }
        for p in 0..5 {
            for q in p + 1..6 {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in &mut a {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (rp, rq) = (a[p], a[q]);
                for k in 0..6 {
                    a[p][k] = c * rp[k] - s * rq[k];
                    a[q][k] = s * rp[k] + c * rq[k];
                }
            }
        }
    }
    (0..6).map(|i| a[i][i]).fold(f64::INFINITY, f64::min).max(0.0).sqrt()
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

/// A link's collision shape: the convex hull of `points` (mm, in the link's frame) grown by
/// `rounding` (mm) in every direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hull {
    /// The link's name in the ROS-Industrial model.
    pub name: &'static str,
    /// How far the shape reaches beyond the points' hull (mm).
    pub rounding: f64,
    /// The hull's vertices.
    pub points: &'static [[f64; 3]],
}

/// The CRB 15000-5/0.95's links, each in its link's frame (`base_link` in the base frame,
/// `link_k` in joint k's frame after its rotation), fitted offline to ROS-Industrial's collision
/// meshes (`examples/fit-arm.rs`): 64 vertices of the mesh's convex hull, chosen greedily (each
/// the hull vertex farthest outside the hull of those before), rounded to 0.1 mm, and the largest
/// distance of any mesh vertex outside their hull, rounded up, as the rounding. So each shape holds
/// its whole mesh (a test reads the meshes) and reaches at most its rounding, 1.1–2.6 mm, past the mesh's convex hull.
/// `link_6` is the flange housing, a 52.5 mm disc 32.6 mm deep behind the flange face.
pub const ARM: [Hull; 7] = [
    Hull {
        name: "base_link",
        rounding: 1.6,
        points: &[
            [88.4, 14.5, 6.8],
            [-124.5, 2.3, 33.8],
            [72.5, 82.5, 0.0],
            [72.5, -82.5, 0.0],
            [28.6, -56.2, 187.5],
            [82.5, 73.5, 0.0],
            [-19.5, 60.0, 187.5],
            [-77.1, -81.4, 0.0],
            [-77.2, 81.3, 0.0],
            [-58.3, -24.1, 187.5],
            [58.3, 24.1, 187.5],
            [-123.7, -50.0, 25.4],
            [-27.6, -68.4, 157.7],
            [69.5, -24.9, 157.7],
            [-124.5, 2.3, 8.2],
            [-58.3, 24.1, 187.5],
            [31.3, 66.8, 157.7],
            [-19.5, -60.0, 187.5],
            [60.0, -19.5, 187.5],
            [28.6, 56.2, 187.5],
            [10.8, -73.6, 154.6],
            [81.9, -73.7, 16.1],
            [-5.4, 74.2, 154.6],
            [-119.9, -50.0, 11.0],
            [74.0, 8.1, 154.6],
            [82.4, -74.2, 0.0],
            [-49.2, 55.0, 157.7],
            [79.1, 79.1, 16.6],
            [55.1, -49.1, 157.7],
            [-124.5, 13.0, 21.0],
            [-41.0, -48.0, 187.5],
            [55.1, 49.1, 157.7],
            [-44.6, 44.6, 187.5],
            [-63.1, 0.0, 187.5],
            [4.9, 62.9, 187.5],
            [4.9, -62.9, 187.5],
            [48.0, -41.0, 187.5],
            [76.4, -81.0, 16.5],
            [-80.2, 77.8, 16.5],
            [87.5, -16.5, 38.4],
            [87.8, -20.0, 0.0],
            [-26.4, 68.9, 157.7],
            [62.9, 4.9, 187.5],
            [44.6, 44.6, 187.5],
            [67.3, 30.2, 157.7],
            [31.3, -66.8, 157.7],
            [-76.9, -80.8, 16.5],
            [-11.4, -73.6, 154.6],
            [-61.9, 40.1, 157.7],
            [87.5, 16.7, 38.2],
            [79.5, 79.6, 0.0],
            [11.4, 73.6, 154.6],
            [78.5, -80.5, 0.0],
            [-123.7, -50.0, 16.6],
            [-74.9, 81.7, 16.1],
            [87.8, 20.1, 0.0],
            [72.3, -8.4, 160.7],
            [-42.5, -60.4, 157.7],
            [-124.5, 10.0, 12.6],
            [-87.5, -18.5, 0.0],
            [73.5, 81.9, 16.5],
            [81.9, 73.7, 16.5],
            [-33.0, 53.8, 187.5],
            [-51.0, -37.1, 187.5],
        ],
    },
    Hull {
        name: "link_1",
        rounding: 2.3,
        points: &[
            [63.6, 6.6, -38.1],
            [-63.6, 1.6, -76.5],
            [-5.1, 112.0, 4.5],
            [63.5, -85.0, -2.1],
            [-1.2, -85.0, 63.6],
            [48.7, 102.1, 39.3],
            [-44.3, -85.0, -45.6],
            [16.9, 104.5, -59.3],
            [-54.1, 102.5, 31.3],
            [47.9, -41.8, -76.5],
            [-57.8, -85.0, 26.3],
            [-50.7, 104.4, -35.2],
            [-2.7, 102.1, 62.5],
            [58.9, 103.2, -20.3],
            [61.4, 16.5, -76.5],
            [27.9, -85.0, -57.1],
            [46.8, -85.0, 42.9],
            [-29.1, -56.5, -76.5],
            [-39.3, 50.0, -76.5],
            [-62.0, -85.0, -14.2],
            [-62.5, 102.9, -0.3],
            [-36.5, -85.0, 52.0],
            [-22.6, 104.5, -57.3],
            [-12.5, -85.0, -62.4],
            [61.1, 102.3, 13.0],
            [-31.4, 102.1, 54.1],
            [54.6, -85.0, -32.6],
            [27.3, 74.9, 57.4],
            [-53.6, -34.2, -76.5],
            [61.3, -16.6, -76.5],
            [20.6, 60.3, -76.5],
            [27.2, 102.5, 56.2],
            [43.8, 104.0, -43.7],
            [26.8, -85.0, 57.6],
            [15.1, -61.7, -76.5],
            [60.0, -85.0, 20.8],
            [-58.1, 25.7, -76.5],
            [46.9, 108.0, 23.1],
            [-15.5, 106.9, 56.3],
            [47.9, 41.8, -76.5],
            [-50.6, 108.0, 13.3],
            [-63.3, -85.0, 5.2],
            [0.5, 103.2, -62.4],
            [25.8, 107.0, 51.7],
            [30.2, 109.9, -23.8],
            [-43.8, 106.0, 41.1],
            [57.8, 107.0, 4.7],
            [-61.0, 74.6, 17.8],
            [-45.3, 74.6, 44.6],
            [-21.6, 109.5, -35.9],
            [-56.8, 106.7, -15.1],
            [-19.9, -85.0, 60.3],
            [52.6, 106.3, 28.3],
            [6.7, -85.0, -63.2],
            [-58.8, 103.2, -20.4],
            [-61.3, -16.6, -76.5],
            [-56.3, 106.3, 20.0],
            [53.4, 106.9, -23.6],
            [-39.2, 104.1, -47.7],
            [-19.7, 75.2, 60.4],
            [-4.0, 106.9, -58.1],
            [56.6, 74.7, 28.7],
            [10.5, 106.0, 59.2],
            [62.5, 102.9, -0.3],
        ],
    },
    Hull {
        name: "link_2",
        rounding: 2.4,
        points: &[
            [65.7, -150.9, 447.0],
            [-65.7, -151.0, 446.8],
            [-20.0, -86.0, 504.4],
            [4.0, -172.1, -2.0],
            [3.1, -151.0, 509.8],
            [-4.4, -151.0, -65.7],
            [62.3, -86.0, -12.6],
            [-62.2, -86.0, -13.0],
            [62.2, -86.0, 456.9],
            [-64.3, -157.9, -3.7],
            [63.3, -159.4, -5.8],
            [-5.7, -86.0, -63.4],
            [-63.5, -86.0, 447.3],
            [37.6, -86.0, 495.3],
            [-41.8, -156.6, 493.9],
            [47.2, -151.3, -46.0],
            [45.8, -155.3, 490.6],
            [-46.0, -151.1, -47.1],
            [40.9, -86.0, -48.7],
            [9.5, -171.9, 446.8],
            [-37.7, -86.0, -51.3],
            [-49.8, -86.0, 483.5],
            [23.4, -161.5, -56.3],
            [-51.4, -164.6, 448.6],
            [-23.3, -161.5, -56.3],
            [2.2, -165.1, 494.6],
            [58.4, -161.7, 459.6],
            [5.9, -86.0, 507.3],
            [-58.4, -158.4, 470.8],
            [-48.7, -161.3, -37.0],
            [-12.4, -160.1, 505.6],
            [20.3, -158.1, 505.1],
            [49.9, -161.0, -36.2],
            [25.7, -151.0, -60.6],
            [-61.6, -150.9, -23.3],
            [60.1, -150.9, -27.1],
            [22.2, -86.0, -59.5],
            [61.7, -151.1, 467.2],
            [-31.9, -169.2, -3.1],
            [-27.3, -150.9, -60.0],
            [55.5, -86.0, 475.0],
            [-55.5, -86.0, -31.0],
            [-63.6, -158.9, 449.7],
            [-3.0, -160.2, -62.7],
            [-30.5, -165.0, 484.6],
            [-25.8, -151.0, 504.5],
            [34.8, -161.7, 493.4],
            [55.6, -86.0, -30.8],
            [42.8, -166.9, -4.2],
            [-59.6, -86.0, 465.9],
            [-0.4, -167.1, -43.2],
            [56.6, -157.8, 474.9],
            [38.7, -159.2, -50.5],
            [64.5, -157.7, 447.6],
            [-36.3, -159.2, -52.2],
            [-60.1, -159.1, -21.0],
            [-55.7, -151.0, 479.2],
            [13.8, -157.9, -63.0],
            [65.7, -151.1, -2.9],
            [-14.4, -171.5, 446.3],
            [-40.8, -86.0, 492.8],
            [27.1, -151.0, 504.0],
            [-44.2, -161.7, 485.2],
            [-53.8, -155.4, -37.1],
        ],
    },
    Hull {
        name: "link_3",
        rounding: 2.6,
        points: &[
            [96.0, 50.0, 126.3],
            [-65.0, 0.0, 2.7],
            [-3.3, 112.0, -6.5],
            [61.7, -85.0, -15.3],
            [96.0, 0.1, 162.6],
            [-1.7, 0.4, -65.0],
            [-43.1, -85.0, 46.6],
            [-31.2, -85.0, -55.3],
            [54.1, 102.1, -31.4],
            [-44.2, 103.5, 43.7],
            [-44.2, 102.4, -44.2],
            [96.0, -49.5, 127.7],
            [16.9, -0.1, 135.2],
            [-63.0, -85.0, -8.2],
            [21.5, -85.0, -59.8],
            [11.1, 103.0, -61.4],
            [46.5, 106.8, 35.6],
            [-62.6, 102.9, 0.3],
            [96.0, 1.5, 57.4],
            [59.7, -30.6, 147.7],
            [56.6, 28.6, 148.1],
            [4.8, 106.8, 58.5],
            [35.4, -85.0, 53.0],
            [96.0, 28.3, 154.4],
            [96.0, -34.0, 150.2],
            [60.8, 105.3, 3.8],
            [56.2, 0.1, 157.0],
            [44.9, -85.0, -44.9],
            [-20.5, 102.2, -59.1],
            [-61.4, -85.0, 16.2],
            [96.0, -36.5, 71.2],
            [-50.0, -85.0, -39.2],
            [-4.1, -85.0, 63.5],
            [96.0, 45.9, 84.1],
            [33.3, 74.4, -54.2],
            [-2.2, -85.0, -63.4],
            [33.5, 102.2, -52.8],
            [-60.9, 0.1, -22.7],
            [31.6, -23.0, 139.5],
            [-58.8, 74.3, 24.4],
            [-24.0, 105.4, 55.9],
            [-59.1, 102.5, -20.2],
            [60.0, -85.0, 21.4],
            [-58.2, 102.6, 22.7],
            [39.7, 106.9, -43.2],
            [26.5, 16.3, 139.2],
            [-0.7, 0.6, 116.8],
            [80.4, -18.2, 158.8],
            [-25.3, 106.9, -52.6],
            [-45.7, 108.2, 22.5],
            [96.0, -49.9, 92.6],
            [72.1, 14.8, 158.7],
            [-52.3, 107.1, -25.0],
            [54.9, -0.4, -34.9],
            [-55.7, -2.9, 33.4],
            [96.0, 38.6, 145.8],
            [60.2, 102.8, -16.5],
            [96.0, -11.6, 161.4],
            [-42.1, 0.0, -49.5],
            [73.0, -40.1, 142.1],
            [2.2, 106.9, -58.4],
            [-16.5, 0.0, -62.9],
            [39.5, -6.7, 149.5],
            [-57.5, 106.9, 10.4],
        ],
    },
    Hull {
        name: "link_4",
        rounding: 2.1,
        points: &[
            [520.8, 75.5, 3.3],
            [97.0, -2.4, 52.8],
            [252.9, 118.1, 0.6],
            [97.0, -52.8, -2.4],
            [97.0, -1.9, -52.8],
            [473.4, 102.9, -49.6],
            [473.0, 105.1, 48.7],
            [258.1, -36.9, 36.9],
            [255.4, -39.0, -35.7],
            [97.0, 52.9, -0.2],
            [246.6, 105.3, -47.5],
            [245.6, 105.5, 47.2],
            [515.3, 108.2, -4.4],
            [496.9, 75.5, -43.1],
            [492.9, 75.5, 45.4],
            [97.0, -39.4, 35.2],
            [97.0, 36.3, 38.4],
            [255.8, -52.7, 0.6],
            [97.0, 34.5, -40.1],
            [509.5, 103.7, 29.8],
            [97.0, -39.4, -35.2],
            [507.6, 103.7, -32.3],
            [254.8, -12.9, -51.2],
            [255.2, -9.9, 51.9],
            [475.3, 117.9, 6.3],
            [216.7, 108.9, -17.7],
            [217.7, 108.7, 20.5],
            [513.2, 75.5, -26.8],
            [514.3, 75.5, 24.8],
            [484.3, 113.1, -29.4],
            [472.9, 75.5, -50.7],
            [518.5, 102.2, 12.1],
            [496.1, 101.8, 42.7],
            [518.3, 101.6, -13.2],
            [97.0, 48.2, -21.9],
            [473.1, 75.6, 50.7],
            [97.0, -21.4, -48.3],
            [490.9, 110.7, 33.7],
            [255.7, -48.5, 20.7],
            [97.0, 19.0, 49.4],
            [97.0, -21.3, 48.4],
            [97.0, -49.7, 18.3],
            [97.0, 48.2, 21.7],
            [490.3, 101.5, -45.8],
            [255.8, -48.9, -19.8],
            [252.2, 114.3, -28.2],
            [253.9, 114.8, 26.3],
            [227.7, 108.1, -35.1],
            [97.0, 23.1, -47.6],
            [491.7, 108.1, -40.2],
            [97.0, -49.0, -19.8],
            [231.0, 107.1, 39.2],
            [508.5, 108.6, 22.5],
            [488.6, 116.4, -9.8],
            [255.7, 101.6, 50.0],
            [472.5, 108.4, -44.9],
            [255.6, -28.7, 44.3],
            [226.8, 113.8, 2.2],
            [508.3, 108.6, -23.1],
            [519.0, 75.5, -13.2],
            [488.6, 106.3, 44.1],
            [255.6, -27.9, -44.8],
            [257.9, 101.6, -50.0],
            [503.9, 75.5, 37.9],
        ],
    },
    Hull {
        name: "link_5",
        rounding: 2.5,
        points: &[
            [68.0, 52.2, 88.3],
            [-127.5, 1.1, 95.1],
            [6.0, 74.5, 51.2],
            [-3.8, -93.5, -4.3],
            [68.0, -5.1, 132.7],
            [-2.9, -0.2, -54.0],
            [-42.0, 74.5, -29.2],
            [37.4, 74.5, -34.7],
            [50.5, -83.1, -12.7],
            [-113.2, -41.1, 112.2],
            [-39.8, -84.6, -32.7],
            [-113.1, 38.9, 114.8],
            [-119.4, 2.3, 31.3],
            [14.4, -84.5, -49.5],
            [68.0, -48.9, 99.9],
            [-119.2, 46.6, 64.5],
            [-119.7, -43.9, 59.8],
            [-112.6, -1.1, 132.3],
            [-6.1, 74.5, -50.7],
            [0.1, -89.0, 47.2],
            [68.0, 35.0, 119.7],
            [68.0, 15.9, 29.0],
            [-44.4, -89.5, 11.0],
            [41.7, -88.8, 22.8],
            [-14.1, -82.9, -50.2],
            [47.5, 74.5, 19.4],
            [-115.5, 51.2, 86.8],
            [49.9, 74.5, -10.8],
            [68.0, -35.4, 119.3],
            [-116.6, -50.5, 88.6],
            [36.6, -81.7, -37.4],
            [-120.6, -14.7, 124.2],
            [-119.8, 17.4, 124.9],
            [38.4, -89.5, -25.2],
            [-43.2, 74.5, 27.5],
            [-31.4, -1.0, -44.0],
            [21.6, 74.5, -46.3],
            [-119.6, 30.5, 42.3],
            [68.0, -39.8, 45.0],
            [-119.7, -28.4, 40.9],
            [-92.8, -21.7, 128.1],
            [-20.1, -89.5, -41.4],
            [-26.6, 74.5, -43.6],
            [-120.6, 37.8, 107.5],
            [-94.1, 19.7, 128.9],
            [-116.0, -23.3, 125.9],
            [68.0, 21.2, 128.5],
            [49.1, 0.2, -22.6],
            [-46.3, -88.6, -12.3],
            [-125.5, -2.4, 49.8],
            [-119.4, -41.2, 106.0],
            [-22.6, -89.5, 40.1],
            [48.3, -88.4, -2.4],
            [22.5, -0.5, -49.2],
            [68.0, 41.8, 46.5],
            [-113.3, 25.3, 125.7],
            [7.7, -89.4, -45.6],
            [24.3, -89.1, 40.2],
            [-30.0, -73.5, -43.6],
            [68.0, 48.5, 101.1],
            [27.1, -88.4, -40.0],
            [68.0, -22.4, 128.0],
            [-50.6, 74.5, -8.0],
            [0.1, -72.9, -52.8],
        ],
    },
    Hull {
        name: "link_6",
        rounding: 1.1,
        points: &[
            [0.0, 0.0, 30.5],
            [-32.6, -4.5, -51.3],
            [-32.4, 52.5, -0.8],
            [-32.5, -52.5, -2.2],
            [-32.5, 0.0, 52.5],
            [-32.5, 0.0, -52.5],
            [0.0, 21.6, -21.6],
            [0.0, -27.5, -13.2],
            [-30.8, -37.6, 36.6],
            [-31.4, 36.9, 37.3],
            [-31.4, 36.9, -37.3],
            [-30.8, -38.8, -35.3],
            [0.0, 27.5, 13.2],
            [-14.6, -14.5, -44.6],
            [0.0, -25.8, 16.2],
            [-14.4, 46.6, -1.1],
            [0.0, -6.8, -29.7],
            [-32.5, -48.8, 19.6],
            [-30.0, 48.9, 18.3],
            [-32.5, -21.6, 47.9],
            [-32.5, -21.6, -47.9],
            [-29.6, 18.8, -48.5],
            [-29.4, 17.6, 48.9],
            [-30.2, 47.7, -21.5],
            [-1.0, 16.8, 26.7],
            [-29.6, -48.1, -19.9],
            [0.0, 30.3, -3.4],
            [-1.0, -31.3, 3.5],
            [-1.0, -16.8, 26.7],
            [-1.0, 7.0, -30.7],
            [-32.5, 21.6, 47.9],
            [-32.5, 21.6, -47.9],
            [-32.5, -46.9, -23.7],
            [-32.5, 46.9, 23.7],
            [-32.5, 46.9, -23.7],
            [-29.1, -9.1, 50.9],
            [-29.6, -51.5, 7.8],
            [0.0, -19.0, -23.8],
            [-29.1, -44.1, 26.9],
            [-29.1, -26.2, 44.5],
            [-32.5, -36.4, -37.9],
            [-32.5, -36.4, 37.9],
            [-30.4, -10.2, -51.3],
            [-32.5, 51.4, 11.1],
            [-29.1, -51.2, -7.0],
            [-29.4, 4.5, 51.7],
            [-29.4, 42.4, 30.1],
            [-29.4, 29.6, 42.7],
            [-32.5, 51.4, -11.1],
            [-29.6, 5.7, -51.7],
            [-1.0, 28.4, -13.7],
            [-30.2, -28.1, -44.1],
            [-29.1, 29.5, -42.5],
            [-15.4, 46.9, 3.0],
            [-29.1, 42.1, -29.9],
            [-32.5, 8.9, 51.8],
            [-32.5, -50.2, -15.4],
            [-32.5, -8.9, 51.8],
            [-32.5, 8.9, -51.8],
            [-32.5, -42.2, 31.2],
            [-32.5, -51.4, 11.1],
            [-32.5, 33.0, 40.9],
            [-32.5, 33.0, -40.9],
            [-1.0, 24.6, 19.6],
        ],
    },
];

/// The frame of each of [`ARM`]'s links in the robot's base frame, for joint angles `deg`.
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
    for (hull, f) in ARM.iter().zip(&frames).skip(2) {
        let at = base.then_local(f);
        let z = hull.points.iter().map(|p| at.point(DVec3::from(*p)).z).fold(f64::INFINITY, f64::min);
        if z - hull.rounding < low.1 {
            low = (hull.name, z - hull.rounding);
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
    fn dexterity_is_the_jacobians_smallest_singular_value() {
        for q in [[10.0, 20.0, -30.0, 40.0, 50.0, 60.0], [0.0, 0.0, 0.0, 0.0, 3.0, 0.0]] {
            let sigma = dexterity(&q, 130.0);
            let (joints, tcp) = chain(&q.map(f64::to_radians), 130.0);
            let jac = jacobian(&joints, &tcp);
            let norm = |v: [f64; 6]| -> f64 {
                (0..6).map(|i| (0..6).map(|k| jac[i][k] * v[k]).sum::<f64>().powi(2)).sum::<f64>().sqrt()
            };
            // No unit joint motion moves the TCP less than σ (a Rayleigh bound) ...
            let mut least = f64::INFINITY;
            for s in 0..2000u32 {
                let v: [f64; 6] = std::array::from_fn(|k| libm::sin(f64::from(s * 7 + k as u32 * 13) * 0.37));
                let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                least = least.min(norm(v.map(|x| x / n)));
            }
            assert!(least >= sigma - 1e-6, "{least} < {sigma}");
            // ... and JᵀJ − σ² I is singular.
            let mut a = [[0.0f64; 6]; 6];
            for i in 0..6 {
                for j in 0..6 {
                    a[i][j] = (0..6).map(|k| jac[k][i] * jac[k][j]).sum::<f64>()
                        - if i == j { sigma * sigma } else { 0.0 };
                }
            }
            assert!(solve_linear(a, [1.0; 6]).is_none_or(|x| x.iter().any(|v| v.abs() > 1e6)), "{q:?}");
        }
        // The wrist's near-singularity (J5 near zero) scores far below a bent wrist.
        let bent = dexterity(&[0.0, 0.0, 0.0, 0.0, 90.0, 0.0], 130.0);
        assert!(dexterity(&[0.0, 0.0, 0.0, 0.0, 2.0, 0.0], 130.0) < 0.3 * bent);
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
