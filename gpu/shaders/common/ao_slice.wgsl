// The slices of the horizon-based estimators, GTAO and the visibility bitmask (twin of
// ssgi_reference::ao::slice, whose docs give the parametrization): the plane through the view
// vector v and the view-space direction (cos φ, sin φ, 0), the normal's projection n_p into
// it (length |n_p|, signed angle γ from v), samples marched both ways on the screen. A
// sample's elevation α on its side is carried as the key κ (sin α below n_p, 2 − sin α past
// it: ao_slice_elevation_key), which orders elevations over the whole slice without an asin.

struct AoSlice {
    // Screen-space step direction (pixels, y down).
    screen: vec2<f32>,
    // |n_p|; 0 where the normal is perpendicular to the slice (no hemisphere in it).
    len: f32,
    cos_n: f32,
    gamma: f32,
    // Side 0's tangent direction t₀ = n_p × axis (length |n_p|; side 1's is −t₀).
    tangent: vec3<f32>,
}

fn ao_slice(v: vec3<f32>, n: vec3<f32>, phi: f32) -> AoSlice {
    let s = sin(phi);
    let c = cos(phi);
    let dir = vec3<f32>(c, s, 0.0);
    let ortho = dir - v * dot(dir, v);
    let axis = normalize(cross(ortho, v));
    let n_proj = n - axis * dot(n, axis);
    let len = length(n_proj);
    if len < 1e-6 {
        return AoSlice(vec2<f32>(c, -s), 0.0, 1.0, 0.0, vec3<f32>(0.0));
    }
    var sign = 1.0;
    if dot(ortho, n_proj) < 0.0 {
        sign = -1.0;
    }
    let cos_n = clamp(dot(n_proj, v) / len, -1.0, 1.0);
    return AoSlice(vec2<f32>(c, -s), len, cos_n, sign * acos(cos_n), cross(n_proj, axis));
}

// The marching of one pixel (twin of ssgi_reference::ao::slice::March): its view-space point
// and normal, view vector, centre, R in pixels at its depth, the step (R_px − 1)/steps, R²,
// and its tile pattern's (rotation, step offset).
struct AoMarch {
    p: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
    centre: vec2<f32>,
    r_px: f32,
    step: f32,
    r2_max: f32,
    rp: vec2<f32>,
}

fn ao_march(pixel: vec2<u32>, radius: f32, steps: u32) -> AoMarch {
    let pd = load_f32x4(gbuffer_position, vec2<i32>(pixel));
    let r_px = radius * pixels_per_metre(screen(), pd.w);
    return AoMarch(
        pd.xyz,
        load_f32x4(gbuffer_normal, vec2<i32>(pixel)).xyz,
        normalize(-pd.xyz),
        vec2<f32>(pixel) + 0.5,
        r_px,
        max(r_px - 1.0, 0.0) / f32(steps),
        radius * radius,
        rotation(frame_tile(pixel)),
    );
}

// The screen angle φ = π (k + o)/N of slice k of N at this pixel.
fn ao_march_phi(m: AoMarch, k: u32, slices: u32) -> f32 {
    let PI = 3.141592653589793;
    return PI * (f32(k) + m.rp.x) / f32(slices);
}

// The sample of step t on `side` of `slice` at this pixel (see ao_slice_sample).
fn ao_march_sample(m: AoMarch, slice: AoSlice, t: u32, side: u32) -> AoSample {
    return ao_slice_sample(slice, m.p, m.centre, t, side, m.rp.y, m.step, m.r2_max);
}

// A sample of a slice: D, its surface minus the pixel's point, |D|² (0 where the sample does
// not count), and its pixel.
struct AoSample {
    dv: vec3<f32>,
    r2: f32,
    pixel: vec2<i32>,
}

// The sample of step t on `side` (0 along the slice's screen direction, 1 against it) from the
// pixel at view-space point p; r2 = 0 where it does not count (outside the image, no surface,
// or not within R: r2_max = R²).
fn ao_slice_sample(
    slice: AoSlice,
    p: vec3<f32>,
    centre: vec2<f32>,
    t: u32,
    side: u32,
    jitter: f32,
    step: f32,
    r2_max: f32,
) -> AoSample {
    let offset = slice.screen * (1.0 + (f32(t) + jitter) * step);
    var q = centre + offset;
    if side == 1u {
        q = centre - offset;
    }
    let pix = pixel_of(screen(), q);
    let none = AoSample(vec3<f32>(0.0), 0.0, pix);
    if pix.x < 0 {
        return none;
    }
    let sd = load_f32x4(gbuffer_position, pix);
    if sd.w <= 0.0 {
        return none;
    }
    let dv = sd.xyz - p;
    let r2 = dot(dv, dv);
    if r2 >= r2_max || r2 == 0.0 {
        return none;
    }
    return AoSample(dv, r2, pix);
}

// sin α of a sample D (|D|² = r2) above the slice's tangent line: n·D / (|D| |n_p|) (the same
// for α and π − α: ao_slice_elevation_key tells them apart).
fn ao_slice_elevation(slice: AoSlice, n: vec3<f32>, dv: vec3<f32>, r2: f32) -> f32 {
    return clamp(dot(n, dv) / (sqrt(r2) * slice.len), -1.0, 1.0);
}

// κ of an elevation whose sine is `sine`, past π/2 (or below −π/2) when `beyond` (cos α < 0):
// sine, 2 − sine or −2 − sine, rising with α over (−π, π) (twin of
// ssgi_reference::ao::slice::elevation_key).
fn ao_elevation_key(sine: f32, beyond: bool) -> f32 {
    if !beyond {
        return sine;
    }
    if sine >= 0.0 {
        return 2.0 - sine;
    }
    return -2.0 - sine;
}

// The elevation α of a key κ (twin of ssgi_reference::ao::slice::elevation_angle).
fn ao_elevation_angle(key: f32) -> f32 {
    let PI = 3.141592653589793;
    if key > 1.0 {
        return PI - asin(2.0 - key);
    }
    if key < -1.0 {
        return -PI - asin(-2.0 - key);
    }
    return asin(key);
}

// κ(α) of a sample D on `side`: its elevation's sine, unfolded past n_p where D·t < 0 for the
// side's tangent t and |sin α| ≥ cos γ (a sample on its own side of v; twin of
// ssgi_reference::ao::slice::Slice::elevation_key).
fn ao_slice_elevation_key(slice: AoSlice, n: vec3<f32>, side: u32, dv: vec3<f32>, r2: f32) -> f32 {
    let sine = ao_slice_elevation(slice, n, dv, r2);
    let along = dot(dv, slice.tangent);
    var reversed = along > 0.0;
    if side == 0u {
        reversed = along < 0.0;
    }
    return ao_elevation_key(sine, reversed && abs(sine) >= slice.cos_n);
}

// GTAO's arc integral ¼ (cos γ + 2h sin γ − cos(2h − γ)) between v and the angle h.
fn ao_slice_arc(slice: AoSlice, h: f32, sin_g: f32) -> f32 {
    return (slice.cos_n + 2.0 * h * sin_g - cos(2.0 * h - slice.gamma)) * 0.25;
}

// W(h) = sign(h) · arc(h): the cosine-weighted measure of the slice from v to h.
fn ao_slice_measure(slice: AoSlice, h: f32, sin_g: f32) -> f32 {
    let w = ao_slice_arc(slice, h, sin_g);
    if h < 0.0 {
        return -w;
    }
    return w;
}

// The open slice's weight |n_p| (cos γ + γ sin γ).
fn ao_slice_open(slice: AoSlice, sin_g: f32) -> f32 {
    return slice.len * (slice.cos_n + slice.gamma * sin_g);
}

// The visibility bitmask's sectors (twin of ssgi_reference::ao::vbao): 32 per slice, sector j
// of a side (j = 0..32 from its end of the tangent line, over n_p, to the other end) centred
// at the elevation β_j = π (j + ½)/32, bit j on side 1 and bit 31 − j on side 0.
const AO_SLICE_SECTORS: u32 = 32u;

// sin β_j, j = 0..16 (the literals of ssgi_reference::ao::vbao::CENTRE_SINES); past n_p,
// j = 16..32, the centres have the sines of 31 − j.
const AO_SLICE_CENTRE_SINES = array<f32, 16>(
    0.049067676, 0.14673047, 0.24298018, 0.33688986, 0.42755508, 0.51410276, 0.5956993, 0.671559,
    0.7409511, 0.8032075, 0.8577286, 0.9039893, 0.94154406, 0.97003126, 0.9891765, 0.99879545,
);

// κ(β_j) of sector j's centre: sin β_j below n_p, 2 − sin β_j past it (twin of
// ssgi_reference::ao::vbao::centre_key).
fn ao_slice_centre_key(j: u32) -> f32 {
    if j < 16u {
        return AO_SLICE_CENTRE_SINES[j];
    }
    return 2.0 - AO_SLICE_CENTRE_SINES[31u - j];
}

// The sectors one sample occludes on `side` from its front and back elevation keys: those j
// with min ≤ κ(β_j) ≤ max. (A sine is the key of an elevation up to π/2, so a version-1
// shader that passes sines keeps its sectors below n_p.)
fn ao_slice_sectors(side: u32, front: f32, back: f32) -> u32 {
    let lo = min(front, back);
    let hi = max(front, back);
    var bits = 0u;
    for (var j = 0u; j < AO_SLICE_SECTORS; j++) {
        let centre = ao_slice_centre_key(j);
        if lo <= centre && centre <= hi {
            if side == 0u {
                bits |= 1u << (31u - j);
            } else {
                bits |= 1u << j;
            }
        }
    }
    return bits;
}

// The sectors a sample occludes on `side` as a slab from its surface back to D − `back`
// (`back` = t v): ao_slice_sectors of its front and back elevation keys (twin of
// ssgi_reference::ao::vbao::slab_sectors).
fn ao_slice_slab(slice: AoSlice, n: vec3<f32>, side: u32, d: AoSample, back: vec3<f32>) -> u32 {
    let front = ao_slice_elevation_key(slice, n, side, d.dv, d.r2);
    let db = d.dv - back;
    let behind = ao_slice_elevation_key(slice, n, side, db, dot(db, db));
    return ao_slice_sectors(side, front, behind);
}

// The sectors' measure over |n_p|: Σ_{k in bits} W(h_{k+1}) − W(h_k), h_k = γ − π/2 + πk/32.
fn ao_slice_sectors_measure(slice: AoSlice, bits: u32, sin_g: f32) -> f32 {
    let PI = 3.141592653589793;
    let HALF_PI = 1.5707963267948966;
    var sum = 0.0;
    var below = ao_slice_measure(slice, slice.gamma - HALF_PI + PI * 0.0, sin_g);
    for (var k = 0u; k < AO_SLICE_SECTORS; k++) {
        let h = slice.gamma - HALF_PI + PI * (f32(k + 1u) / f32(AO_SLICE_SECTORS));
        let above = ao_slice_measure(slice, h, sin_g);
        if (bits & (1u << k)) != 0u {
            sum += above - below;
        }
        below = above;
    }
    return sum;
}
