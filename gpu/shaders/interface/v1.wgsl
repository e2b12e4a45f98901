// ssgi pass interface, version 1 (docs/pass-interface-v1.md). ssgi prepends this file, the
// screen and hash helpers and the `Params` struct generated from the shader's TOML to the
// user's module; the user writes `@compute @workgroup_size(8, 8) fn main(...)` and no
// bindings of their own.

// The camera. View space: right-handed, +Y up, looking down -Z, metres.
struct InterfaceCamera {
    // View -> wgpu clip space (NDC z in [0, 1]), and its inverse.
    proj: mat4x4<f32>,
    inv_proj: mat4x4<f32>,
    // World -> view, and view -> world.
    view: mat4x4<f32>,
    inv_view: mat4x4<f32>,
    // (width, height, 1 / width, 1 / height), pixels.
    resolution: vec4<f32>,
    // (near, far, p00, p11): the clip planes, metres, and proj's diagonal (the x and y scales
    // that `to_pixel(screen(), v)` uses).
    clip: vec4<f32>,
    // (frame, 0, 0, 0): the frame index of a sequence, 0 for a still image (pass interface
    // v2, docs/pass-interface-v2.md). The built-in passes turn their patterns by it
    // (`frame_tile`).
    frame: vec4<u32>,
}

@group(0) @binding(0) var<uniform> camera: InterfaceCamera;
// View-space position (xyz) and linear depth (w, metres; 0 where no surface is seen).
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
// View-space shading normal (xyz).
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
// View-space geometric (face) normal (xyz).
@group(0) @binding(3) var gbuffer_geonormal: texture_2d<u32>;
// Linear RGB albedo (xyz).
@group(0) @binding(4) var gbuffer_albedo: texture_2d<u32>;
// The shader's own parameter block (declared in its TOML).
@group(0) @binding(5) var<uniform> params: Params;
// The output, one element per pixel, row-major from the top row: `f32` for AO (quantity
// `ao`), `vec4<f32>` with w = 0 for light (`direct`, `onebounce`).
@group(0) @binding(6) var<storage, read_write> output: array<OUTPUT_TYPE>;

// Optional inputs: bound only where `main` reads them.

// The environment: a lat-long map of linear RGB radiance (xyz), `size` = (width, height,
// levels, 0) texels of level 0, row 0 at the zenith (1×1 for a constant sky), followed in
// `texels` by its prefiltered levels, each half the sides of the one before; read it with
// `environment_radiance` (the map) or `environment_radiance_lod` (a prefiltered level).
struct InterfaceEnvironment {
    size: vec4<u32>,
    texels: array<vec4<f32>>,
}
@group(0) @binding(7) var<storage, read> environment: InterfaceEnvironment;
// The depth-peeled back layer's view-space position and linear depth (w; 0 where there is no
// second surface): the nearest surface behind the front one at each pixel.
@group(0) @binding(8) var gbuffer_back_position: texture_2d<u32>;

// The scene's reflective shadow maps (Dachsbacher and Stamminger 2005), as
// ssgi_reference::rsm::generate renders them for the parameter block's `resolution`:
// `size` = (side, views, 0, 0), and each view's world → clip matrix (wgpu clip space, map row
// 0 at the top). Texel (x, y) of view v is light t = v·side² + y·side + x of rsm_position,
// rsm_normal and rsm_flux (world position, unit normal, reflected flux Φ_p; xyz); E_p of a
// light is `pixel_light(t, x, n)`.
struct InterfaceRsm {
    size: vec4<u32>,
    view_proj: array<mat4x4<f32>>,
}
@group(0) @binding(10) var<storage, read> rsm: InterfaceRsm;
@group(0) @binding(11) var<storage, read> rsm_position: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read> rsm_normal: array<vec4<f32>>;
@group(0) @binding(13) var<storage, read> rsm_flux: array<vec4<f32>>;
// The same maps as one texture array, three layers per view: layer 3v holds view v's
// positions, 3v + 1 its normals, 3v + 2 its fluxes (f32 bit patterns, xyz), texel (x, y) of
// each layer being light t above. Read them with `rsm_texel` and `pixel_light_at`: a gather's
// invocations read scattered texels, which a texture fetches in one vector gather where a
// software adapter (lavapipe) loads a storage buffer lane by lane.
@group(0) @binding(14) var rsm_maps: texture_2d_array<u32>;

// The frame before (pass interface v2, docs/pass-interface-v2.md), for a temporal pass run
// over a sequence (`ssgi check --frames N`): this shader's own output of the frame before
// (zeros on the first frame), one element per pixel as `output`;
@group(0) @binding(59) var<storage, read> history: array<OUTPUT_TYPE>;
// per pixel two vec4, (m.x, m.y, d', 0) and (n', 0): the motion vector m (pixels: the pixel's
// centre plus m is where its surface point was in the frame before), the point's linear depth
// d' and view-space normal n' there (d' = 0: no history: the first frame, or off screen);
@group(0) @binding(60) var<storage, read> motion: array<vec4<f32>>;
// the frame before's G-buffer position (w: linear depth) and normal, to tell a disocclusion.
@group(0) @binding(61) var history_position: texture_2d<u32>;
@group(0) @binding(62) var history_normal: texture_2d<u32>;

// Where `pixel`'s surface point was in the frame before (pixel coordinates, continuous).
fn previous_position(pixel: vec2<u32>) -> vec2<f32> {
    return vec2<f32>(pixel) + vec2<f32>(0.5) + motion[2u * output_index(pixel)].xy;
}

// The point's linear depth (0: no history) and normal in the frame before.
fn previous_depth(pixel: vec2<u32>) -> f32 {
    return motion[2u * output_index(pixel)].z;
}
fn previous_normal(pixel: vec2<u32>) -> vec3<f32> {
    return motion[2u * output_index(pixel) + 1u].xyz;
}

// Whether the frame before's texel `q` saw the same surface as `pixel`'s reprojected point:
// covered, its depth within `depth_tolerance` (relative) and its normal within
// `normal_threshold` (cosine) of the point's.
fn history_agrees(pixel: vec2<u32>, q: vec2<i32>, depth_tolerance: f32, normal_threshold: f32) -> bool {
    let size = vec2<i32>(camera.resolution.xy);
    let d = previous_depth(pixel);
    if d <= 0.0 || any(q < vec2<i32>(0)) || any(q >= size) {
        return false;
    }
    let hd = load_f32x4(history_position, q).w;
    let hn = load_f32x4(history_normal, q).xyz;
    return hd > 0.0 && abs(hd - d) <= depth_tolerance * d && dot(hn, previous_normal(pixel)) >= normal_threshold;
}

// The frame before's output at texel `q` (inside the image).
fn history_at(q: vec2<i32>) -> OUTPUT_TYPE {
    return history[u32(q.y) * u32(camera.resolution.x) + u32(q.x)];
}

// One texel of the maps: the pixel light's world position, unit normal and flux Φ_p.
struct RsmTexel {
    position: vec3<f32>,
    normal: vec3<f32>,
    flux: vec3<f32>,
}

// Texel (x, y) of view `view` of the maps (light t = view·side² + y·side + x of the
// rsm_position, rsm_normal and rsm_flux arrays, the same values).
fn rsm_texel(texel: vec2<u32>, view: u32) -> RsmTexel {
    let layer = 3u * view;
    return RsmTexel(
        bitcast<vec4<f32>>(textureLoad(rsm_maps, texel, layer, 0)).xyz,
        bitcast<vec4<f32>>(textureLoad(rsm_maps, texel, layer + 1u, 0)).xyz,
        bitcast<vec4<f32>>(textureLoad(rsm_maps, texel, layer + 2u, 0)).xyz,
    );
}

// E_p(x, n) of texel (x, y) of view `view` (pixel_light of its light t, read from the maps).
fn pixel_light_at(texel: vec2<u32>, view: u32, x: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let p = rsm_texel(texel, view);
    return pixel_light_of(p.position, p.normal, p.flux, x, n);
}

// The projection as the screen helpers take it: (p00, p11, width, height).
fn screen() -> vec4<f32> {
    return vec4<f32>(camera.clip.z, camera.clip.w, camera.resolution.x, camera.resolution.y);
}

// The G-buffer texel of `pixel`, as four f32.
fn gbuffer(t: texture_2d<u32>, pixel: vec2<i32>) -> vec4<f32> {
    return load_f32x4(t, pixel);
}

// Whether a surface is seen at `pixel` (inside the image, linear depth > 0).
fn covered(pixel: vec2<i32>) -> bool {
    let size = vec2<i32>(camera.resolution.xy);
    if any(pixel < vec2<i32>(0)) || any(pixel >= size) {
        return false;
    }
    return load_f32x4(gbuffer_position, pixel).w > 0.0;
}

// The per-pixel rotation and offset of the built-in passes' sample patterns (twin of
// ssgi_reference::ao::rotation_pattern): for tile index r (see tile_index),
// ((r + ½) / 16, ((7 r mod 16) + ½) / 16), both exact in f32.
fn rotation(r: u32) -> vec2<f32> {
    return vec2<f32>((f32(r) + 0.5) / 16.0, (f32((7u * r) % 16u) + 0.5) / 16.0);
}

// The pattern index of `pixel` in this frame (twin of ssgi_reference::ao::frame_tile): the
// tile's index advanced by 5 per frame, mod 16.
fn frame_tile(pixel: vec2<u32>) -> u32 {
    return (tile_index(pixel) + (5u * camera.frame.x) % 16u) % 16u;
}

// The output index of `pixel`.
fn output_index(pixel: vec2<u32>) -> u32 {
    return pixel.y * u32(camera.resolution.x) + pixel.x;
}


// The view-space point p in world space.
fn to_world_point(p: vec3<f32>) -> vec3<f32> {
    return (camera.inv_view * vec4<f32>(p, 1.0)).xyz;
}

// The view-space direction w in world space (camera.inv_view's rotation).
fn to_world(w: vec3<f32>) -> vec3<f32> {
    let m = mat3x3<f32>(camera.inv_view[0].xyz, camera.inv_view[1].xyz, camera.inv_view[2].xyz);
    return m * w;
}

// Probes: what the estimator did at one pixel, for the lab's probe view and
// `ssgi check --probe X,Y`. `probe(pixel, tag, a, b)` records (a, b) under `tag` when `pixel`
// is the probed one; in an ordinary run it does nothing (its body is empty, and the compiler
// drops the call). The lab draws the tags below; any other number is listed as it is.
// PROBE_SAMPLE: a = (x, y, open, depth): a sample point at pixel coordinates (x, y) (−1, −1
// when it is behind the camera), open = 1 when it did not occlude, its linear depth.
const PROBE_SAMPLE: u32 = 1u;
// PROBE_HORIZON: a = (φ, h, w, 0): the horizon in screen direction φ (radians, counter-
// clockwise from +x with y up), its elevation h above the tangent plane (radians), the
// direction's weight w.
const PROBE_HORIZON: u32 = 2u;
// PROBE_LIGHT: a = (x, y, open, λ) as PROBE_SAMPLE, b = (r, g, b, 0): the radiance the
// sample's direction would let through.
const PROBE_LIGHT: u32 = 3u;
// PROBE_VPL: a = (x, y, view, w): a pixel light at texel (x, y) of RSM view `view`, gathered
// with weight w; b = (r, g, b, t): its contribution w·E_p (irradiance, before ρ/π) and its
// index t.
const PROBE_VPL: u32 = 4u;
// PROBE_SECTORS: a = (φ, w, γ, mask): a slice of a visibility bitmask in screen direction φ,
// its weight w (|n_p|), the projected normal's angle γ from the view vector, and the 32-bit
// mask of occluded sectors (bitcast to f32; bit k covers the angles γ − π/2 + π [k, k+1]/32
// from the view vector); b = (the open sectors' weighted measure, the whole slice's, cos γ,
// 0).
const PROBE_SECTORS: u32 = 5u;
PROBE_BODY
