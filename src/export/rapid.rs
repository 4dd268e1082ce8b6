//! The RAPID writer: a program as a `MODULE CartonFold` for the GoFa's controller.

use std::fmt::Write as _;

use super::program::*;
use crate::cell::ik as robot;
use crate::cell::reach::Face;
use crate::geometry::round;

fn num(v: f64) -> String {
    let s = format!("{:.3}", round(v, 3));
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

fn q(o: &[f64; 4]) -> String {
    o.iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(",")
}

fn xyz(p: &[f64; 3]) -> String {
    p.iter().map(|v| num(*v)).collect::<Vec<_>>().join(",")
}

/// The program as a RAPID module: `MODULE CartonFold` with `PROC main()`.
#[must_use]
pub fn rapid(program: &Program) -> String {
    let h = &program.header;
    let datum = h.work_object.object_frame.position;
    let mut targets: Vec<(String, String)> = Vec::new();
    let mut body = String::new();
    let target = |p: &Pose, targets: &mut Vec<(String, String)>| -> String {
        let name = format!("p{}", targets.len() + 1);
        let rel = [p.position[0] - datum[0], p.position[1] - datum[1], p.position[2] - datum[2]];
        let conf = p.joints.map_or([0; 4], |j| robot::confdata(&j)).map(|c| c.to_string()).join(",");
        let value = format!("[[{}],[{}],[{conf}],[9E9,9E9,9E9,9E9,9E9,9E9]]", xyz(&rel), q(&p.orientation));
        let verdict = if p.reachable { "" } else { " ! outside the wrist-centre envelope" };
        targets.push((name.clone(), format!("{value};{verdict}")));
        name
    };
    // The joint positions moves pass through (jointtargets).
    let mut joints: Vec<(String, String)> = Vec::new();
    let via = |q: &[f64; 6], joints: &mut Vec<(String, String)>| -> String {
        let name = format!("j{}", joints.len() + 1);
        joints.push((name.clone(), format!("[[{}],[9E9,9E9,9E9,9E9,9E9,9E9]]", q.map(num).join(","))));
        name
    };
    let wobj = "tSuction \\WObj:=wobjBench";
    let s = &h.signals;
    let (tz, fz) = (&h.zones.travel, &h.zones.fold);
    for p in &program.primitives {
        match p {
            Primitive::Home { .. } => {
                let _ = writeln!(body, "    MoveAbsJ jHome, vTravel, fine, tSuction;");
            }
            Primitive::Stabilizer { on, cups } => {
                let _ = writeln!(body, "    ! stabilizer cups {}", cups.join(", "));
                let _ = writeln!(body, "    SetDO {}, {};", s.stabilizers, u8::from(*on));
            }
            Primitive::Approach { crease, pose, .. } => {
                let t = target(pose, &mut targets);
                let _ = writeln!(body, "    ! crease {crease}");
                let _ = writeln!(body, "    MoveJ {t}, vTravel, {tz}, {wobj};");
            }
            Primitive::Grasp { pose, dwell, panel, face, .. } => {
                let t = target(pose, &mut targets);
                let _ = writeln!(
                    body,
                    "    ! grasp panel {panel} on its {} face",
                    if *face == Face::Inside { "inside" } else { "outside" }
                );
                let _ = writeln!(body, "    MoveL {t}, vFold, fine, {wobj};");
                let _ = writeln!(body, "    SetDO {}, 1;", s.vacuum);
                let _ = writeln!(body, "    WaitDI {}, 1 \\MaxTime:=2;", s.vacuum_ok);
                let _ = writeln!(body, "    WaitTime {};", num(*dwell));
            }
            Primitive::Fold { segments, angle, .. } => {
                let _ = writeln!(body, "    ! fold {} deg in {} arc(s)", num(*angle), segments.len());
                let _ = writeln!(body, "    CirPathMode \\PathFrame;");
                for seg in segments {
                    let (c, e) = (target(&seg.circle_point, &mut targets), target(&seg.end, &mut targets));
                    let _ = writeln!(body, "    MoveC {c}, {e}, vFold, {fz}, {wobj};");
                }
            }
            Primitive::Release { dwell, .. } => {
                let _ = writeln!(body, "    SetDO {}, 0;", s.vacuum);
                let _ = writeln!(body, "    WaitTime {};", num(*dwell));
            }
            Primitive::Retreat { pose, .. } => {
                let t = target(pose, &mut targets);
                let _ = writeln!(body, "    MoveL {t}, vTravel, {tz}, {wobj};");
            }
            Primitive::Via { joints: q, .. } => {
                let j = via(q, &mut joints);
                let _ = writeln!(body, "    MoveAbsJ {j}, vTravel, {tz}, tSuction;");
            }
            Primitive::PlaceSupport {
                crease, pick_approach, pick, place_via, place_approach, place, ..
            } => {
                let (a, b, c, d) = (
                    target(pick_approach, &mut targets),
                    target(pick, &mut targets),
                    target(place_approach, &mut targets),
                    target(place, &mut targets),
                );
                let _ = writeln!(body, "    ! L-support into crease {crease}");
                let _ = writeln!(body, "    MoveJ {a}, vTravel, {tz}, {wobj};");
                let _ = writeln!(body, "    MoveL {b}, vFold, fine, {wobj};");
                let _ = writeln!(body, "    SetDO {}, 1;", s.vacuum);
                let _ = writeln!(body, "    WaitTime 0.3;");
                let _ = writeln!(body, "    MoveL {a}, vTravel, {tz}, {wobj};");
                for q in place_via {
                    let j = via(q, &mut joints);
                    let _ = writeln!(body, "    MoveAbsJ {j}, vTravel, {tz}, tSuction;");
                }
                let _ = writeln!(body, "    MoveJ {c}, vTravel, {tz}, {wobj};");
                let _ = writeln!(body, "    MoveL {d}, vFold, fine, {wobj};");
                let _ = writeln!(body, "    SetDO {}, 0;", s.vacuum);
                let _ = writeln!(body, "    WaitTime 0.3;");
                let _ = writeln!(body, "    MoveL {c}, vTravel, {tz}, {wobj};");
            }
            Primitive::Wait { seconds } => {
                let _ = writeln!(body, "    WaitTime {};", num(*seconds));
            }
        }
    }
    let p = &h.provenance;
    let uf = &h.work_object.user_frame;
    let of = &h.work_object.object_frame;
    let mut out = String::new();
    let _ = writeln!(out, "MODULE CartonFold");
    // Never silently unsafe: what the planner could not verify heads the module.
    let unverified = &h.unverified;
    if !unverified.is_empty() {
        let _ = writeln!(
            out,
            "  ! WARNING: NOT VERIFIED SAFE. Check these {} points before running:",
            unverified.len()
        );
        for line in unverified {
            let _ = writeln!(out, "  !   {line}");
        }
    }
    let _ = writeln!(
        out,
        "  ! {} - carton \"{}\", sequence {}",
        p.planner,
        p.carton.replace('"', "'"),
        p.sequence.join(" ")
    );
    let _ = writeln!(
        out,
        "  ! {} ({}); lengths mm, angles deg; targets relative to wobjBench",
        PROGRAM_FORMAT, h.robot.variant
    );
    let _ = writeln!(
        out,
        "  PERS tooldata tSuction := [TRUE,[[{}],[{}]],[{},[0,0,{}],[1,0,0,0],0,0,0]];",
        xyz(&h.tool.tcp.position),
        q(&h.tool.tcp.orientation),
        num(h.tool.mass),
        num(h.tool.tcp.position[2] * 0.5)
    );
    let _ = writeln!(
        out,
        "  TASK PERS wobjdata wobjBench := [FALSE,TRUE,\"\",[[{}],[{}]],[[{}],[{}]]];",
        xyz(&uf.position),
        q(&uf.orientation),
        xyz(&of.position),
        q(&of.orientation)
    );
    let j = h.robot.home.map(num).join(",");
    let _ = writeln!(out, "  CONST jointtarget jHome := [[{j}],[9E9,9E9,9E9,9E9,9E9,9E9]];");
    let v = |sp: &Speed| format!("[{},{},5000,1000]", num(sp.tcp), num(sp.orientation));
    let _ = writeln!(out, "  CONST speeddata vTravel := {};", v(&h.speeds.travel));
    let _ = writeln!(out, "  CONST speeddata vFold := {};", v(&h.speeds.fold));
    for (name, value) in &joints {
        let _ = writeln!(out, "  CONST jointtarget {name} := {value};");
    }
    for (name, value) in &targets {
        let _ = writeln!(out, "  CONST robtarget {name} := {value}");
    }
    let _ = writeln!(out);
    let _ = writeln!(out, "  PROC main()");
    // With the arm modelled each target's confdata is the checked branch's, and the controller
    // is held to it; without, the confdata is unknown and the controller picks. The tracked
    // paths may pass the offset wrist's J5 = 0, which `SingArea \Wrist` lets the controller cross.
    let conf = if h.robot.arm_model { "On" } else { "Off" };
    let _ = writeln!(out, "    ConfJ \\{conf};");
    let _ = writeln!(out, "    ConfL \\{conf};");
    let _ = writeln!(out, "    SingArea \\Wrist;");
    out += &body;
    let _ = writeln!(out, "  ENDPROC");
    let _ = writeln!(out, "ENDMODULE");
    ascii(&out)
}

/// The module as ASCII, which every RAPID controller reads: degrees spelled out, dashes and
/// ellipses plain, any other character outside ASCII (in a carton's, panel's or crease's name:
/// comments only, the module's own names being ASCII) as `?`.
fn ascii(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            _ if ch.is_ascii() => out.push(ch),
            '°' => out.push_str(" deg"),
            '—' | '–' | '−' => out.push('-'),
            '…' => out.push_str("..."),
            _ => out.push('?'),
        }
    }
    out
}
