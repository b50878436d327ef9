//! The creature's skeleton in its rest pose and the body primitives laid along it.
//!
//! Conventions (glTF 2.0 §3.4): +Y up, the creature faces +Z, its left side is +X; metres.
//! Every bone's rest rotation is the identity, so in the rest pose each joint's local axes are
//! the world axes: a leg swings about local X, the spine bends sideways about local Y. Joint
//! positions are given in world space here; the model stores parent-relative translations.
//! All lengths below are for `size` 1 (shoulder height about 0.8 m) and are scaled at the end.

use glam::Vec3;

use super::field::Prim;
use super::params::CreatureParams;
use crate::fur::rng::SplitMix64;

/// A body part: one UV chart family and one colour/length region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) enum Part {
    Torso,
    Neck,
    Head,
    EarL,
    EarR,
    FrontL,
    FrontR,
    HindL,
    HindR,
    Tail,
}

impl Part {
    pub const ALL: [Part; 10] = [
        Part::Torso,
        Part::Neck,
        Part::Head,
        Part::EarL,
        Part::EarR,
        Part::FrontL,
        Part::FrontR,
        Part::HindL,
        Part::HindR,
        Part::Tail,
    ];

    pub fn index(self) -> usize {
        self as usize
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Bone {
    pub name: String,
    pub parent: Option<usize>,
    /// Rest position of the joint in world space.
    pub pos: Vec3,
    pub part: Part,
    /// Local fur length 0..1 of the skin this bone carries.
    pub fur: f32,
}

/// One leg's joints, root to tip: upper joint (hip / shoulder), middle (knee / elbow),
/// distal (hock / wrist), paw (toe knuckles), toe tip.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Leg {
    pub joints: [usize; 5],
    pub front: bool,
    /// +1 left, -1 right.
    pub side: f32,
}

/// UV chart axis of a part: a polyline of points and the reference direction for angle 0.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub points: Vec<Vec3>,
    pub reference: Vec3,
}

#[derive(Debug, Clone)]
pub(crate) struct Rig {
    pub bones: Vec<Bone>,
    pub prims: Vec<Prim>,
    /// In gait order: left hind, left fore, right hind, right fore.
    pub legs: [Leg; 4],
    pub scapulae: [usize; 2],
    pub root: usize,
    /// Pelvis, spine_1..spine_4, chest.
    pub spine: Vec<usize>,
    pub neck: [usize; 2],
    pub head: usize,
    pub jaw: usize,
    /// [left, right] x [base, tip].
    pub ears: [[usize; 2]; 2],
    pub tail: Vec<usize>,
    /// One per [`Part::ALL`].
    pub axes: Vec<Axis>,
    /// Scale of the whole creature (`size`).
    pub size: f32,
    /// Rest hip height, for gait amplitudes.
    pub leg_height: f32,
    /// Where the face's features sit (rest pose, world space, scaled).
    pub face: Face,
}

/// The face's landmarks, for the eyes and nose (bare, glossy geometry) and the coat's mask.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Face {
    /// Inside the head behind each eye [left, right], and the direction the eye looks.
    pub eye_sockets: [(Vec3, Vec3); 2],
    /// Eye radius.
    pub eye_radius: f32,
    /// Inside the muzzle's tip, and the direction it points.
    pub nose_socket: (Vec3, Vec3),
    /// Nose pad radius.
    pub nose_radius: f32,
    /// The head joint, the stop (between the eyes, where the brow meets the muzzle) and the
    /// muzzle's tip.
    pub head: Vec3,
    pub stop: Vec3,
    pub muzzle_tip: Vec3,
    /// The head's size factor times `size` (1 for the default wolf of size 1).
    pub scale: f32,
}

struct Builder {
    bones: Vec<Bone>,
    prims: Vec<Prim>,
}

impl Builder {
    fn bone(
        &mut self,
        name: &str,
        parent: Option<usize>,
        pos: Vec3,
        part: Part,
        fur: f32,
    ) -> usize {
        self.bones.push(Bone {
            name: name.to_owned(),
            parent,
            pos,
            part,
            fur,
        });
        self.bones.len() - 1
    }

    #[allow(clippy::too_many_arguments)]
    fn prim(
        &mut self,
        bone: usize,
        a: Vec3,
        b: Vec3,
        ra: f32,
        rb: f32,
        k: f32,
        squash: Option<(Vec3, f32)>,
    ) {
        self.prims.push(Prim {
            a,
            b,
            ra,
            rb,
            k,
            bone,
            squash,
        });
    }
}

/// Builds the rest skeleton and body for `p` (assumed validated).
pub(crate) fn build(p: &CreatureParams) -> Rig {
    // A few percent of seeded variation on every proportion: two seeds give two individuals.
    let mut rng = SplitMix64::new(p.seed ^ 0x5EED_C0DE_F00D_u64);
    let mut j = |x: f32| x * (1.0 + 0.03 * rng.signed());
    let leg = j(p.leg_length);
    let body = j(p.body_length);
    let neck_len = j(p.neck_length);
    let snout = j(p.snout_length);
    let tail_len = j(p.tail_length);
    let ear = j(p.ear_size);
    let g = j(p.girth);
    // A wolf's head is large for its body: 1.1 times the unit the shapes below are given in.
    let head_size = 1.1 * j(p.head_size);
    let deep = j(p.chest_depth);
    let waist = j(p.waist);
    let bush = p.tail_bush;
    let ruff = p.ruff;

    let lh = 0.5 * leg; // hip / shoulder joint height
    let zp = -0.30 * body; // pelvis
    let zc = 0.30 * body; // chest
    let mut b = Builder {
        bones: Vec::new(),
        prims: Vec::new(),
    };
    let x_squash = Some((Vec3::X, 1.3));

    // Spine: pelvis, four spine joints with a slight arch, chest.
    let root = b.bone("root", None, Vec3::ZERO, Part::Torso, 0.5);
    let pelvis_pos = Vec3::new(0.0, lh + 0.05, zp);
    let chest_pos = Vec3::new(0.0, lh + 0.07, zc);
    let pelvis = b.bone("pelvis", Some(root), pelvis_pos, Part::Torso, 0.55);
    let mut spine = vec![pelvis];
    for i in 1..=4 {
        let t = i as f32 / 5.0;
        let pos =
            pelvis_pos.lerp(chest_pos, t) + Vec3::Y * (0.025 * (std::f32::consts::PI * t).sin());
        let parent = *spine.last().unwrap_or(&pelvis);
        spine.push(b.bone(
            &format!("spine_{i}"),
            Some(parent),
            pos,
            Part::Torso,
            0.5 + 0.1 * t + 0.25 * (ruff - 1.0).max(0.0) * t * t,
        ));
    }
    let chest = b.bone(
        "chest",
        Some(spine[4]),
        chest_pos,
        Part::Torso,
        (0.75 * ruff).min(1.0),
    );
    spine.push(chest);
    // Torso radii: rounded haunches, a tucked-up waist, a deep ribcage.
    let radii = [0.112, 0.098 * waist, 0.092 * waist, 0.118, 0.14, 0.15];
    for i in 0..5 {
        let (a, c) = (spine[i], spine[i + 1]);
        b.prim(
            a,
            b.bones[a].pos,
            b.bones[c].pos,
            radii[i] * g,
            radii[i + 1] * g,
            0.08,
            x_squash,
        );
    }
    // The ribcage hangs below the spine, deepest behind the forelegs; the belly line rises
    // from it to the waist.
    let keel = |t: f32| -0.05 * deep * t;
    b.prim(
        spine[3],
        b.bones[spine[3]].pos + Vec3::new(0.0, keel(0.5), 0.0),
        chest_pos + Vec3::new(0.0, keel(1.0), -0.03),
        0.1 * g,
        0.125 * g * deep.sqrt(),
        0.09,
        Some((Vec3::X, 1.35)),
    );
    // Brisket: the deep chest between the forelegs.
    b.prim(
        chest,
        chest_pos + Vec3::new(0.0, -0.02 * deep, 0.0),
        chest_pos + Vec3::new(0.0, -0.07 * deep, 0.085),
        0.13 * g,
        0.085 * g,
        0.08,
        x_squash,
    );

    // Neck and head.
    let head_pos = chest_pos + Vec3::new(0.0, 0.17 + 0.12 * neck_len, 0.13 + 0.12 * neck_len);
    let neck1_pos = chest_pos.lerp(head_pos, 0.3);
    let neck2_pos = chest_pos.lerp(head_pos, 0.65);
    let neck1 = b.bone(
        "neck_1",
        Some(chest),
        neck1_pos,
        Part::Neck,
        (0.9 * ruff).min(1.0),
    );
    let neck2 = b.bone(
        "neck_2",
        Some(neck1),
        neck2_pos,
        Part::Neck,
        (0.55 * ruff).min(1.0),
    );
    let head = b.bone("head", Some(neck2), head_pos, Part::Head, 0.12);
    b.prim(
        neck1,
        chest_pos + Vec3::new(0.0, 0.03, 0.04),
        neck1_pos,
        0.13 * g,
        0.105 * g,
        0.07,
        Some((Vec3::X, 1.15)),
    );
    b.prim(
        neck1,
        neck1_pos,
        neck2_pos,
        0.105 * g,
        0.085 * g,
        0.05,
        Some((Vec3::X, 1.15)),
    );
    b.prim(
        neck2,
        neck2_pos,
        head_pos,
        0.085 * g,
        0.07 * g,
        0.05,
        Some((Vec3::X, 1.1)),
    );
    let hs = head_size;
    let at = |x: f32, y: f32, z: f32| head_pos + Vec3::new(x, y, z) * hs;
    // The skull: broad behind the eyes, with cheekbones that make the head a wedge seen from
    // above, and brows that rise above the muzzle (the stop).
    b.prim(
        head,
        at(0.0, 0.012, -0.035),
        at(0.0, 0.01, 0.02),
        0.068 * hs,
        0.062 * hs,
        0.04,
        Some((Vec3::X, 1.08)),
    );
    for side in [1.0f32, -1.0] {
        b.prim(
            head,
            at(side * 0.036, -0.016, -0.01),
            at(side * 0.026, -0.022, 0.045),
            0.04 * hs,
            0.03 * hs,
            0.03,
            None,
        );
        b.prim(
            head,
            at(side * 0.024, 0.032, 0.042),
            at(side * 0.022, 0.03, 0.056),
            0.026 * hs,
            0.022 * hs,
            0.025,
            None,
        );
    }
    // The muzzle: long, a little narrower than deep, tapering to the nose.
    let muzzle_tip = at(0.0, -0.032, 0.215 * snout);
    let snout_bone = b.bone(
        "snout",
        Some(head),
        at(0.0, -0.015, 0.06),
        Part::Head,
        0.045,
    );
    b.prim(
        snout_bone,
        at(0.0, -0.01, 0.07),
        muzzle_tip - Vec3::Z * (0.012 * hs),
        0.04 * hs,
        0.024 * hs,
        0.03,
        Some((Vec3::X, 1.18)),
    );
    let jaw_pos = at(0.0, -0.045, 0.0);
    let jaw = b.bone("jaw", Some(head), jaw_pos, Part::Head, 0.08);
    b.prim(
        jaw,
        at(0.0, -0.046, 0.03),
        at(0.0, -0.054, 0.18 * snout),
        0.033 * hs,
        0.016 * hs,
        0.025,
        Some((Vec3::Y, 1.3)),
    );
    let face = Face {
        eye_sockets: [1.0f32, -1.0].map(|side| {
            (
                at(side * 0.012, 0.018, 0.062),
                Vec3::new(side * 0.78, 0.12, 0.62).normalize(),
            )
        }),
        eye_radius: 0.0105 * hs,
        nose_socket: (
            muzzle_tip - Vec3::Z * (0.02 * hs),
            Vec3::new(0.0, 0.12, 1.0).normalize(),
        ),
        nose_radius: 0.0135 * hs,
        head: head_pos,
        stop: at(0.0, 0.03, 0.075),
        muzzle_tip,
        scale: hs,
    };
    // Ears: upright triangles, wide at the base and pointed (ear_point), flattened front to
    // back, set high and tilted a little outwards.
    let mut ears = [[0; 2]; 2];
    let point = p.ear_point;
    for (k, side) in [1.0f32, -1.0].into_iter().enumerate() {
        let part = if k == 0 { Part::EarL } else { Part::EarR };
        let s = if k == 0 { "L" } else { "R" };
        let base = at(side * 0.042, 0.058, -0.028);
        let e = ear * hs;
        let height = 0.07 + 0.05 * point;
        let mid = base + Vec3::new(side * 0.013, 0.5 * height, 0.004) * e;
        let tip = base + Vec3::new(side * 0.026, height, 0.008) * e;
        let e0 = b.bone(&format!("ear_{s}"), Some(head), base, part, 0.06);
        let e1 = b.bone(&format!("ear_tip_{s}"), Some(e0), mid, part, 0.05);
        let flat = Some((Vec3::Z, 2.6));
        // One cone from a wide base to the tip, in two bones; a blunt tip when less pointed.
        let width = 0.042 * e;
        let tip_r = width * (0.08 + 0.8 * (1.0 - point).max(0.0));
        let tip_r = tip_r.min(0.6 * width);
        let mid_r = 0.5 * (width + tip_r);
        b.prim(
            e0,
            base - Vec3::Y * (0.014 * hs),
            mid,
            width,
            mid_r,
            0.008,
            flat,
        );
        b.prim(e1, mid, tip, mid_r, tip_r, 0.006, flat);
        ears[k] = [e0, e1];
    }

    // Legs, gait order: LH, LF, RH, RF.
    let mut legs = Vec::new();
    let mut scapulae = [0; 2];
    for (k, (front, side)) in [(false, 1.0f32), (true, 1.0), (false, -1.0), (true, -1.0)]
        .into_iter()
        .enumerate()
    {
        let s = if side > 0.0 { "L" } else { "R" };
        let x = |w: f32| side * w * g;
        if front {
            let part = if side > 0.0 {
                Part::FrontL
            } else {
                Part::FrontR
            };
            let scap_pos = Vec3::new(x(0.06), lh + 0.13, zc - 0.03);
            let shoulder = Vec3::new(x(0.095), lh * 0.92, zc + 0.055);
            let elbow = Vec3::new(x(0.09), lh * 0.6, zc - 0.05);
            let wrist = Vec3::new(x(0.085), lh * 0.16, zc + 0.01);
            let knuckle = Vec3::new(x(0.085), 0.032, zc + 0.03);
            let toe = Vec3::new(x(0.085), 0.024, zc + 0.085);
            let sc = b.bone(&format!("scapula_{s}"), Some(chest), scap_pos, part, 0.75);
            let up = b.bone(&format!("upper_arm_{s}"), Some(sc), shoulder, part, 0.55);
            let fo = b.bone(&format!("forearm_{s}"), Some(up), elbow, part, 0.35);
            let ha = b.bone(&format!("hand_{s}"), Some(fo), wrist, part, 0.25);
            let pa = b.bone(&format!("front_paw_{s}"), Some(ha), knuckle, part, 0.15);
            let to = b.bone(&format!("front_toe_{s}"), Some(pa), toe, part, 0.15);
            b.prim(
                sc,
                scap_pos,
                shoulder,
                0.055 * g,
                0.065 * g,
                0.05,
                Some((Vec3::X, 1.3)),
            );
            b.prim(
                up,
                shoulder,
                elbow,
                0.062 * g,
                0.04 * g,
                0.04,
                Some((Vec3::X, 1.25)),
            );
            b.prim(
                fo,
                elbow,
                wrist,
                0.037 * g,
                0.022 * g,
                0.03,
                Some((Vec3::X, 1.2)),
            );
            b.prim(ha, wrist, knuckle, 0.021 * g, 0.023 * g, 0.02, None);
            b.prim(
                pa,
                knuckle,
                toe - Vec3::Z * 0.01,
                0.034 * g,
                0.028 * g,
                0.02,
                Some((Vec3::Y, 1.5)),
            );
            scapulae[usize::from(side < 0.0)] = sc;
            legs.push(Leg {
                joints: [up, fo, ha, pa, to],
                front,
                side,
            });
        } else {
            let part = if side > 0.0 { Part::HindL } else { Part::HindR };
            let hip = Vec3::new(x(0.085), lh, zp);
            let knee = Vec3::new(x(0.1), lh * 0.6, zp + 0.09 * leg);
            let hock = Vec3::new(x(0.09), lh * 0.3, zp - 0.085 * leg);
            let knuckle = Vec3::new(x(0.085), 0.032, zp - 0.03 * leg);
            let toe = Vec3::new(x(0.085), 0.024, zp + 0.02);
            let th = b.bone(&format!("thigh_{s}"), Some(pelvis), hip, part, 0.7);
            let sh = b.bone(&format!("shin_{s}"), Some(th), knee, part, 0.4);
            let fo = b.bone(&format!("foot_{s}"), Some(sh), hock, part, 0.25);
            let pa = b.bone(&format!("hind_paw_{s}"), Some(fo), knuckle, part, 0.15);
            let to = b.bone(&format!("hind_toe_{s}"), Some(pa), toe, part, 0.15);
            // The haunch: a full thigh muscle behind the hip.
            b.prim(
                th,
                hip + Vec3::new(0.0, 0.03, -0.03),
                knee,
                0.09 * g,
                0.042 * g,
                0.05,
                Some((Vec3::X, 1.3)),
            );
            b.prim(
                sh,
                knee,
                hock,
                0.044 * g,
                0.021 * g,
                0.03,
                Some((Vec3::X, 1.35)),
            );
            b.prim(fo, hock, knuckle, 0.02 * g, 0.022 * g, 0.02, None);
            b.prim(
                pa,
                knuckle,
                toe - Vec3::Z * 0.01,
                0.034 * g,
                0.028 * g,
                0.02,
                Some((Vec3::Y, 1.5)),
            );
            legs.push(Leg {
                joints: [th, sh, fo, pa, to],
                front,
                side,
            });
        }
        let _ = k;
    }

    // Tail: a chain that leaves the rump slightly upwards and droops towards the tip.
    let mut tail = Vec::new();
    let mut pos = pelvis_pos + Vec3::new(0.0, 0.04, -0.12);
    let seg = 0.055 * tail_len;
    let mut parent = pelvis;
    let count = 8;
    for i in 0..count {
        let fur = ((0.75 + 0.25 * i as f32 / (count - 1) as f32) * bush).min(1.0);
        let t = b.bone(
            &format!("tail_{}", i + 1),
            Some(parent),
            pos,
            Part::Tail,
            fur,
        );
        tail.push(t);
        parent = t;
        let angle = 0.25 - 0.17 * i as f32; // radians above horizontal
        pos += Vec3::new(0.0, angle.sin(), -angle.cos()) * seg;
    }
    let tip = b.bone("tail_tip", Some(parent), pos, Part::Tail, bush.min(1.0));
    tail.push(tip);
    for i in 0..count {
        let t = i as f32 / count as f32;
        // Thick at the root, fullest a third of the way, thin at the tip.
        let r = |t: f32| (0.028 + 0.045 * bush.sqrt() * t * (1.0 - t) * 2.0) * (1.0 - 0.5 * t) * g;
        let (a, c) = (b.bones[tail[i]].pos, b.bones[tail[i + 1]].pos);
        b.prim(
            tail[i],
            a,
            c,
            r(t),
            r((i + 1) as f32 / count as f32),
            0.03,
            None,
        );
    }

    let pts = |ids: &[usize], bones: &[Bone]| ids.iter().map(|&i| bones[i].pos).collect::<Vec<_>>();
    let torso_axis = {
        let mut v = vec![pelvis_pos + Vec3::new(0.0, 0.0, -0.12)];
        v.extend(pts(&spine, &b.bones));
        v.push(chest_pos + Vec3::new(0.0, -0.04, 0.12));
        // Every axis runs the way the hair lies (head to tail, down the legs, out along the
        // ears and the tail), so the charts' v grows with the grooming direction.
        v.reverse();
        v
    };
    let leg_axis = |l: &Leg, bones: &[Bone], extra: Option<usize>| {
        let mut ids: Vec<usize> = extra.into_iter().collect();
        ids.extend(l.joints);
        pts(&ids, bones)
    };
    let axes = Part::ALL
        .iter()
        .map(|part| match part {
            Part::Torso => Axis {
                points: torso_axis.clone(),
                reference: Vec3::Y,
            },
            Part::Neck => Axis {
                points: vec![head_pos, neck2_pos, neck1_pos, chest_pos],
                reference: Vec3::Y,
            },
            Part::Head => Axis {
                points: vec![
                    muzzle_tip + Vec3::Z * 0.02,
                    head_pos,
                    head_pos + Vec3::new(0.0, 0.0, -0.09) * hs,
                ],
                reference: Vec3::Y,
            },
            Part::EarL | Part::EarR => {
                let e = ears[usize::from(*part == Part::EarR)];
                let base = b.bones[e[0]].pos;
                let mid = b.bones[e[1]].pos;
                Axis {
                    points: vec![base - Vec3::Y * 0.02, mid, mid + (mid - base) * 1.1],
                    reference: Vec3::Z,
                }
            }
            Part::FrontL | Part::FrontR => {
                let side = usize::from(*part == Part::FrontR);
                let l = &legs[1 + 2 * side];
                Axis {
                    points: leg_axis(l, &b.bones, Some(scapulae[side])),
                    reference: Vec3::X * l.side,
                }
            }
            Part::HindL | Part::HindR => {
                let l = &legs[2 * usize::from(*part == Part::HindR)];
                Axis {
                    points: leg_axis(l, &b.bones, None),
                    reference: Vec3::X * l.side,
                }
            }
            Part::Tail => Axis {
                points: pts(&tail, &b.bones),
                reference: Vec3::Y,
            },
        })
        .collect();

    let mut rig = Rig {
        bones: b.bones,
        prims: b.prims,
        legs: [legs[0], legs[1], legs[2], legs[3]],
        scapulae,
        root,
        spine,
        neck: [neck1, neck2],
        head,
        jaw,
        ears,
        tail,
        axes,
        size: p.size,
        leg_height: lh * p.size,
        face,
    };
    rig.scale(p.size);
    rig
}

impl Rig {
    fn scale(&mut self, s: f32) {
        for bone in &mut self.bones {
            bone.pos *= s;
        }
        for p in &mut self.prims {
            p.a *= s;
            p.b *= s;
            p.ra *= s;
            p.rb *= s;
            p.k *= s;
        }
        let f = &mut self.face;
        for (c, _) in &mut f.eye_sockets {
            *c *= s;
        }
        f.nose_socket.0 *= s;
        f.eye_radius *= s;
        f.nose_radius *= s;
        f.head *= s;
        f.stop *= s;
        f.muzzle_tip *= s;
        f.scale *= s;
        for a in &mut self.axes {
            for p in &mut a.points {
                *p *= s;
            }
        }
    }
}
