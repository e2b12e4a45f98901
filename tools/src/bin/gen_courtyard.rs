//! Generates scenes/courtyard.obj and .mtl: a procedural cloister with the geometry that makes
//! screen-space methods fail — contact shadows, creases, thin occluders, curved surfaces.
//!
//! A paved court (every paving stone a separate slab, so the floor is full of creases)
//! surrounded by a three-step stylobate carrying fluted columns with entasis, plinths and
//! capitals; semicircular arches and an entablature between the columns; a portico roof and
//! a back wall behind them; balustrades of thin bars between the columns of two sides; a
//! fountain basin with a sphere in it, and irregular boulders on the paving.
//!
//! Deterministic: the only randomness is the project's hash. Run from the repository root:
//! `cargo run --release -p ssgi-tools --bin gen-courtyard` (writes scenes/courtyard.{obj,mtl}).

use std::f32::consts::{PI, TAU};
use std::fmt::Write as _;
use std::path::PathBuf;

use glam::{Vec3, vec3};
use ssgi_reference::hash::{pcg4d, unit_float};

/// Materials: name and linear RGB albedo.
const MATERIALS: [(&str, [f32; 3]); 6] = [
    ("paving", [0.42, 0.40, 0.38]),
    ("stone", [0.72, 0.68, 0.60]),
    ("plaster", [0.62, 0.30, 0.22]),
    ("bronze", [0.30, 0.20, 0.10]),
    ("rock", [0.40, 0.38, 0.36]),
    ("water", [0.10, 0.16, 0.20]),
];

/// Triangles with per-vertex normals, grouped by material.
#[derive(Default)]
struct Builder {
    v: Vec<Vec3>,
    n: Vec<Vec3>,
    /// (material, vertex indices, normal indices)
    faces: Vec<(usize, [usize; 3], [usize; 3])>,
    /// Flat-face normals already written, by their value rounded to 1e-4.
    flat: std::collections::HashMap<[i32; 3], usize>,
}

impl Builder {
    fn vertex(&mut self, p: Vec3) -> usize {
        self.v.push(p);
        self.v.len() - 1
    }

    /// A flat-face normal, shared with every face of the same orientation.
    fn normal(&mut self, n: Vec3) -> usize {
        let n = n.normalize();
        let key = (n * 1e4).round().as_ivec3().to_array();
        let len = self.n.len();
        *self.flat.entry(key).or_insert_with(|| {
            self.n.push(n);
            len
        })
    }

    /// A flat quad a b c d (counter-clockwise seen from the outside).
    fn quad(&mut self, m: usize, a: Vec3, b: Vec3, c: Vec3, d: Vec3) {
        let n = self.normal((b - a).cross(c - a) + (c - a).cross(d - a));
        let [ia, ib, ic, id] = [a, b, c, d].map(|p| self.vertex(p));
        self.faces.push((m, [ia, ib, ic], [n; 3]));
        self.faces.push((m, [ia, ic, id], [n; 3]));
    }

    /// An axis-aligned box from `lo` to `hi`, without its bottom face when `bottom` is false.
    fn cuboid(&mut self, m: usize, lo: Vec3, hi: Vec3, bottom: bool) {
        let p = |x: usize, y: usize, z: usize| {
            vec3(
                if x == 0 { lo.x } else { hi.x },
                if y == 0 { lo.y } else { hi.y },
                if z == 0 { lo.z } else { hi.z },
            )
        };
        self.quad(m, p(0, 1, 1), p(1, 1, 1), p(1, 1, 0), p(0, 1, 0)); // +y
        self.quad(m, p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)); // +z
        self.quad(m, p(1, 0, 0), p(0, 0, 0), p(0, 1, 0), p(1, 1, 0)); // −z
        self.quad(m, p(1, 0, 1), p(1, 0, 0), p(1, 1, 0), p(1, 1, 1)); // +x
        self.quad(m, p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0)); // −x
        if bottom {
            self.quad(m, p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1)); // −y
        }
    }

    /// A smooth surface of revolution around the vertical axis through `base`: radius
    /// r(φ, t) for t in [0, 1] along the height `h`, `seg` segments around, `rings` along.
    fn revolve(
        &mut self,
        m: usize,
        base: Vec3,
        h: f32,
        seg: usize,
        rings: usize,
        r: impl Fn(f32, f32) -> f32,
    ) {
        let at = |k: usize, l: usize| {
            let (phi, t) = (TAU * k as f32 / seg as f32, l as f32 / rings as f32);
            base + vec3(r(phi, t) * phi.cos(), h * t, r(phi, t) * phi.sin())
        };
        let first = self.v.len();
        for l in 0..=rings {
            for k in 0..seg {
                self.v.push(at(k, l));
            }
        }
        // Normals by central differences of the parametric surface.
        let first_n = self.n.len();
        for l in 0..=rings {
            for k in 0..seg {
                let du = at((k + 1) % seg, l) - at((k + seg - 1) % seg, l);
                let dv = at(k, (l + 1).min(rings)) - at(k, l.saturating_sub(1));
                self.n.push(dv.cross(du).normalize());
            }
        }
        let idx = |k: usize, l: usize| l * seg + (k % seg);
        for l in 0..rings {
            for k in 0..seg {
                let q = [idx(k, l), idx(k + 1, l), idx(k + 1, l + 1), idx(k, l + 1)];
                let v = q.map(|i| first + i);
                let n = q.map(|i| first_n + i);
                self.faces.push((m, [v[0], v[2], v[1]], [n[0], n[2], n[1]]));
                self.faces.push((m, [v[0], v[3], v[2]], [n[0], n[3], n[2]]));
            }
        }
    }

    /// A smooth deformed sphere: radius r(direction).
    fn blob(&mut self, m: usize, centre: Vec3, seg: usize, r: impl Fn(Vec3) -> f32) {
        let rings = seg / 2;
        let dir = |k: usize, l: usize| {
            let (phi, theta) = (TAU * k as f32 / seg as f32, PI * l as f32 / rings as f32);
            vec3(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            )
        };
        let at = |k: usize, l: usize| centre + dir(k, l) * r(dir(k, l));
        let first = self.v.len();
        let first_n = self.n.len();
        for l in 0..=rings {
            for k in 0..seg {
                self.v.push(at(k, l));
                let du = at((k + 1) % seg, l) - at((k + seg - 1) % seg, l);
                let dv = at(k, (l + 1).min(rings)) - at(k, l.saturating_sub(1));
                let n = du.cross(dv);
                self.n.push(if n.length() > 1e-9 {
                    n.normalize()
                } else {
                    dir(k, l)
                });
            }
        }
        let idx = |k: usize, l: usize| l * seg + (k % seg);
        for l in 0..rings {
            for k in 0..seg {
                let q = [idx(k, l), idx(k + 1, l), idx(k + 1, l + 1), idx(k, l + 1)];
                let (v, n) = (q.map(|i| first + i), q.map(|i| first_n + i));
                if l > 0 {
                    self.faces.push((m, [v[0], v[1], v[2]], [n[0], n[1], n[2]]));
                }
                if l + 1 < rings {
                    self.faces.push((m, [v[0], v[2], v[3]], [n[0], n[2], n[3]]));
                }
            }
        }
    }

    /// A half-annulus arch in the plane through `a` and `b` (its springing points, same
    /// height), extruded by `depth` along the horizontal normal of that plane.
    fn arch(&mut self, m: usize, a: Vec3, b: Vec3, thickness: f32, depth: f32, seg: usize) {
        let centre = (a + b) * 0.5;
        let axis = (b - a).normalize();
        let side = axis.cross(Vec3::Y) * (depth * 0.5);
        let r_in = (b - a).length() * 0.5;
        let r_out = r_in + thickness;
        let p = |k: usize, r: f32| {
            let t = PI * k as f32 / seg as f32;
            centre - axis * (r * t.cos()) + Vec3::Y * (r * t.sin())
        };
        for k in 0..seg {
            let (i0, i1, o0, o1) = (p(k, r_in), p(k + 1, r_in), p(k, r_out), p(k + 1, r_out));
            self.quad(m, i0 + side, i1 + side, o1 + side, o0 + side); // front face
            self.quad(m, o0 - side, o1 - side, i1 - side, i0 - side); // back face
            self.quad(m, i1 + side, i0 + side, i0 - side, i1 - side); // intrados
            self.quad(m, o0 + side, o1 + side, o1 - side, o0 - side); // extrados
        }
    }

    fn write(&self, obj: &mut String) {
        let _ = writeln!(obj, "mtllib courtyard.mtl");
        let f = |x: f32| {
            let s = format!("{x:.4}");
            if s == "-0.0000" {
                "0.0000".to_string()
            } else {
                s
            }
        };
        for v in &self.v {
            let _ = writeln!(obj, "v {} {} {}", f(v.x), f(v.y), f(v.z));
        }
        for n in &self.n {
            let _ = writeln!(obj, "vn {} {} {}", f(n.x), f(n.y), f(n.z));
        }
        for (m, (name, _)) in MATERIALS.iter().enumerate() {
            let _ = writeln!(obj, "o {name}\nusemtl {name}");
            for (fm, v, n) in &self.faces {
                if *fm == m {
                    let _ = writeln!(
                        obj,
                        "f {}//{} {}//{} {}//{}",
                        v[0] + 1,
                        n[0] + 1,
                        v[1] + 1,
                        n[1] + 1,
                        v[2] + 1,
                        n[2] + 1
                    );
                }
            }
        }
    }
}

/// A random number in [0, 1) from the project's hash.
fn rnd(a: u32, b: u32) -> f32 {
    unit_float(pcg4d([a, b, 0x5eed, 7])[0])
}

const PAVING: usize = 0;
const STONE: usize = 1;
const PLASTER: usize = 2;
const BRONZE: usize = 3;
const ROCK: usize = 4;
const WATER: usize = 5;

fn main() -> std::io::Result<()> {
    let mut b = Builder::default();

    // Court: paving stones 0.48 m with 2 cm joints over [−9, 9] × [−7, 7], on a ground plane.
    let (hx, hz) = (9.0f32, 7.0f32);
    b.quad(
        PAVING,
        vec3(-14.0, 0.0, 12.0),
        vec3(14.0, 0.0, 12.0),
        vec3(14.0, 0.0, -12.0),
        vec3(-14.0, 0.0, -12.0),
    );
    let tile = 0.5;
    for ix in 0..(2.0 * hx / tile) as i32 {
        for iz in 0..(2.0 * hz / tile) as i32 {
            let x = -hx + ix as f32 * tile + 0.01;
            let z = -hz + iz as f32 * tile + 0.01;
            let top = 0.02 + 0.01 * rnd(ix as u32, iz as u32);
            b.cuboid(
                PAVING,
                vec3(x, 0.0, z),
                vec3(x + tile - 0.02, top, z + tile - 0.02),
                false,
            );
        }
    }

    // Stylobate: three steps, each 0.15 m high and 0.35 m deep, around the court.
    let (sx, sz) = (hx + 0.2, hz + 0.2);
    for s in 0..3 {
        let inset = s as f32 * 0.35;
        let (y0, y1) = (s as f32 * 0.15, (s + 1) as f32 * 0.15);
        let (ox, oz) = (sx + 3.2, sz + 3.2);
        let (ix, iz) = (sx + inset, sz + inset);
        // Four slabs forming a rectangular ring [−o, o] minus (−i, i).
        b.cuboid(STONE, vec3(-ox, y0, iz), vec3(ox, y1, oz), false);
        b.cuboid(STONE, vec3(-ox, y0, -oz), vec3(ox, y1, -iz), false);
        b.cuboid(STONE, vec3(-ox, y0, -iz), vec3(-ix, y1, iz), false);
        b.cuboid(STONE, vec3(ix, y0, -iz), vec3(ox, y1, iz), false);
    }
    let floor = 0.45;

    // Columns on a rectangle 1.4 m outside the steps, spaced 2 m.
    let (cx, cz) = (sx + 1.45, sz + 1.45);
    let mut columns = Vec::new();
    let nx = (2.0 * cx / 2.0).round() as i32;
    let nz = (2.0 * cz / 2.0).round() as i32;
    for k in 0..=nx {
        let x = -cx + 2.0 * cx * k as f32 / nx as f32;
        columns.push(vec3(x, floor, cz));
        columns.push(vec3(x, floor, -cz));
    }
    for k in 1..nz {
        let z = -cz + 2.0 * cz * k as f32 / nz as f32;
        columns.push(vec3(cx, floor, z));
        columns.push(vec3(-cx, floor, z));
    }
    let shaft_h = 3.6;
    for &c in &columns {
        b.cuboid(
            STONE,
            c + vec3(-0.4, 0.0, -0.4),
            c + vec3(0.4, 0.25, 0.4),
            false,
        );
        // Fluted shaft with entasis: r = r₀ (1 − 0.12 t²) (1 + 0.035 cos 20φ).
        b.revolve(STONE, c + Vec3::Y * 0.25, shaft_h, 80, 16, |phi, t| {
            0.28 * (1.0 - 0.12 * t * t) * (1.0 + 0.035 * (20.0 * phi).cos())
        });
        let top = c + Vec3::Y * (0.25 + shaft_h);
        b.revolve(STONE, top, 0.15, 40, 3, |_, t| 0.25 + 0.15 * t);
        b.cuboid(
            STONE,
            top + vec3(-0.45, 0.15, -0.45),
            top + vec3(0.45, 0.35, 0.45),
            true,
        );
    }
    let spring = floor + 0.25 + shaft_h + 0.35;

    // Arches between neighbouring columns of each side, then the entablature above them.
    let sides = [
        (vec3(-cx, spring, cz), vec3(cx, spring, cz), nx),
        (vec3(-cx, spring, -cz), vec3(cx, spring, -cz), nx),
        (vec3(cx, spring, -cz), vec3(cx, spring, cz), nz),
        (vec3(-cx, spring, -cz), vec3(-cx, spring, cz), nz),
    ];
    for &(a, e, n) in &sides {
        for k in 0..n {
            let p0 = a + (e - a) * (k as f32 / n as f32);
            let p1 = a + (e - a) * ((k + 1) as f32 / n as f32);
            let d = (p1 - p0).normalize() * 0.45;
            b.arch(STONE, p0 + d, p1 - d, 0.3, 0.6, 32);
        }
    }
    let arch_top = spring + (2.0 * cx / nx as f32) * 0.5 - 0.45 + 0.3;
    // The entablature rests on the arches' crowns.
    let (t0, t1) = (arch_top, arch_top + 0.5);
    b.cuboid(
        STONE,
        vec3(-cx - 0.45, t0, cz - 0.3),
        vec3(cx + 0.45, t1, cz + 0.3),
        true,
    );
    b.cuboid(
        STONE,
        vec3(-cx - 0.45, t0, -cz - 0.3),
        vec3(cx + 0.45, t1, -cz + 0.3),
        true,
    );
    b.cuboid(
        STONE,
        vec3(cx - 0.3, t0, -cz + 0.3),
        vec3(cx + 0.3, t1, cz - 0.3),
        true,
    );
    b.cuboid(
        STONE,
        vec3(-cx - 0.3, t0, -cz + 0.3),
        vec3(-cx + 0.3, t1, cz - 0.3),
        true,
    );

    // Back walls 2.6 m behind the columns and the portico roof between them.
    let (wx, wz, wall_h) = (cx + 2.6, cz + 2.6, arch_top + 0.5);
    for (lo, hi) in [
        (
            vec3(-wx - 0.3, floor, wz),
            vec3(wx + 0.3, wall_h + 0.4, wz + 0.3),
        ),
        (
            vec3(-wx - 0.3, floor, -wz - 0.3),
            vec3(wx + 0.3, wall_h + 0.4, -wz),
        ),
        (vec3(wx, floor, -wz), vec3(wx + 0.3, wall_h + 0.4, wz)),
        (vec3(-wx - 0.3, floor, -wz), vec3(-wx, wall_h + 0.4, wz)),
    ] {
        b.cuboid(PLASTER, lo, hi, false);
    }
    for (lo, hi) in [
        (vec3(-wx, wall_h, cz + 0.3), vec3(wx, wall_h + 0.2, wz)),
        (vec3(-wx, wall_h, -wz), vec3(wx, wall_h + 0.2, -cz - 0.3)),
        (
            vec3(cx + 0.3, wall_h, -cz - 0.3),
            vec3(wx, wall_h + 0.2, cz + 0.3),
        ),
        (
            vec3(-wx, wall_h, -cz - 0.3),
            vec3(-cx - 0.3, wall_h + 0.2, cz + 0.3),
        ),
    ] {
        b.cuboid(STONE, lo, hi, true);
    }

    // Balustrades between the columns of the two long sides: bars every 12 cm, a top rail.
    for z in [cz, -cz] {
        for k in 0..nx {
            let x0 = -cx + 2.0 * cx * k as f32 / nx as f32 + 0.5;
            let x1 = -cx + 2.0 * cx * (k + 1) as f32 / nx as f32 - 0.5;
            let bars = ((x1 - x0) / 0.12) as usize;
            for i in 0..=bars {
                let x = x0 + (x1 - x0) * i as f32 / bars as f32;
                b.revolve(BRONZE, vec3(x, floor, z), 0.9, 8, 1, |_, _| 0.012);
            }
            b.cuboid(
                BRONZE,
                vec3(x0 - 0.02, floor + 0.9, z - 0.03),
                vec3(x1 + 0.02, floor + 0.95, z + 0.03),
                true,
            );
        }
    }

    // Fountain: an octagonal basin wall and a sphere on a pedestal inside it.
    for k in 0..8 {
        let (a0, a1) = (TAU * k as f32 / 8.0, TAU * (k + 1) as f32 / 8.0);
        let (r0, r1) = (1.6f32, 1.85f32);
        let p = |a: f32, r: f32, y: f32| vec3(r * a.cos(), y, r * a.sin());
        let h = 0.55;
        b.quad(
            STONE,
            p(a0, r1, 0.0),
            p(a1, r1, 0.0),
            p(a1, r1, h),
            p(a0, r1, h),
        );
        b.quad(
            STONE,
            p(a1, r0, 0.0),
            p(a0, r0, 0.0),
            p(a0, r0, h),
            p(a1, r0, h),
        );
        b.quad(
            STONE,
            p(a0, r0, h),
            p(a0, r1, h),
            p(a1, r1, h),
            p(a1, r0, h),
        );
        b.quad(
            WATER,
            p(a0, 0.0, 0.35),
            p(a0, r0, 0.35),
            p(a1, r0, 0.35),
            p(a1, 0.0, 0.35),
        );
    }
    b.revolve(STONE, vec3(0.0, 0.35, 0.0), 0.5, 32, 4, |_, t| {
        0.22 - 0.08 * t
    });
    b.blob(STONE, vec3(0.0, 1.2, 0.0), 96, |_| 0.35);

    // Boulders: deformed spheres resting on the paving (radial noise from the hash).
    for k in 0..14u32 {
        let x = -7.0 + 14.0 * rnd(k, 1);
        let z = -5.5 + 11.0 * rnd(k, 2);
        if x.abs() < 2.6 && z.abs() < 2.6 {
            continue; // not inside the fountain
        }
        let r = 0.25 + 0.35 * rnd(k, 3);
        let bumps: Vec<(Vec3, f32)> = (0..6u32)
            .map(|q| {
                let d = vec3(
                    rnd(k, 10 + q) - 0.5,
                    rnd(k, 20 + q) - 0.5,
                    rnd(k, 30 + q) - 0.5,
                );
                (d.normalize_or(Vec3::Y), 0.25 + 0.45 * rnd(k, 40 + q))
            })
            .collect();
        let radius = move |d: Vec3| {
            r * (1.0
                + bumps
                    .iter()
                    .map(|(c, a)| a * d.dot(*c).max(0.0).powi(4))
                    .sum::<f32>())
                * if d.y < -0.3 { 0.8 } else { 1.0 }
        };
        let sink = r * 0.75;
        b.blob(ROCK, vec3(x, sink, z), 48, radius);
    }

    let dir: PathBuf = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| "scenes".into());
    let mut obj = String::new();
    let _ = writeln!(
        obj,
        "# courtyard: procedural cloister, {} triangles. Generated by tools/src/bin/gen_courtyard.rs;\n# do not edit, regenerate.",
        b.faces.len()
    );
    b.write(&mut obj);
    std::fs::write(dir.join("courtyard.obj"), obj)?;
    let mut mtl =
        String::from("# Albedos (linear RGB) of the courtyard. Generated by gen_courtyard.rs.\n");
    for (name, kd) in MATERIALS {
        let _ = writeln!(mtl, "newmtl {name}\nKd {} {} {}\n", kd[0], kd[1], kd[2]);
    }
    std::fs::write(dir.join("courtyard.mtl"), mtl)?;
    eprintln!(
        "courtyard: {} triangles, {} vertices → {}",
        b.faces.len(),
        b.v.len(),
        dir.display()
    );
    Ok(())
}
