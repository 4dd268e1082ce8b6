//! The 5/0.95 arm's kinematics: forward, a damped-least-squares inverse within the joint limits,
//! the Jacobian's dexterity, the links' frames.

use glam::{DQuat, DVec3};

use super::arm::{ARM, AXES, LIMITS, ORIGINS};
use crate::geometry::Frame;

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
