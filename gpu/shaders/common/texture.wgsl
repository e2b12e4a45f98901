// Base-colour maps: twin of ssgi_reference::scene::texture (the rule) and
// ssgi_reference::scene::Mesh::albedo_at; the buffer's layout is gpu/src/texture.rs's. The
// including shader declares
//   var<storage, read> albedo_maps: array<u32>;
// (the sRGB table, 12 words per map, then the texels: r | g << 8 | b << 16 | a << 24).
//
//   ρ = factor · T(M·uv),  T at LOD 0: nearest, or bilinear over texel centres at half-integers
//   of the sRGB-decoded texels, each index wrapped by its axis' mode.

const ALBEDO_MAP_WORDS: u32 = 12u;
const ALBEDO_SRGB_WORDS: u32 = 256u;
// Texel coordinates are clamped to ±2²⁴ (where f32 stops counting integers), as on the CPU.
const ALBEDO_TEXEL_LIMIT: f32 = 16777216.0;

// i mod n into 0..n, i of either sign (GLSL's % is undefined for negative operands).
fn albedo_rem(i: i32, n: i32) -> i32 {
    if i >= 0 {
        return i % n;
    }
    return n - 1 - (-(i + 1)) % n;
}

// Texel index i wrapped into 0..n: 0 repeat, 1 clamp to edge, 2 mirrored repeat.
fn albedo_wrap(i: i32, n: i32, mode: u32) -> i32 {
    if mode == 1u {
        return clamp(i, 0, n - 1);
    }
    if mode == 2u {
        let m = albedo_rem(i, 2 * n);
        if m < n {
            return m;
        }
        return 2 * n - 1 - m;
    }
    return albedo_rem(i, n);
}

fn albedo_srgb(code: u32) -> f32 {
    return bitcast<f32>(albedo_maps[code & 255u]);
}

// The linear RGB of texel (i, j) of the map whose record starts at word r.
fn albedo_texel(r: u32, i: i32, j: i32) -> vec3<f32> {
    let w = i32(albedo_maps[r + 1u]);
    let h = i32(albedo_maps[r + 2u]);
    let flags = albedo_maps[r + 3u];
    let x = albedo_wrap(i, w, flags & 3u);
    let y = albedo_wrap(j, h, (flags >> 2u) & 3u);
    let t = albedo_maps[albedo_maps[r] + u32(y * w + x)];
    return vec3<f32>(albedo_srgb(t), albedo_srgb(t >> 8u), albedo_srgb(t >> 16u));
}

// T(M·uv) of map `map` (0-based).
fn albedo_map_sample(map: u32, uv_in: vec2<f32>) -> vec3<f32> {
    let r = ALBEDO_SRGB_WORDS + ALBEDO_MAP_WORDS * map;
    let m0 = bitcast<f32>(albedo_maps[r + 4u]);
    let m1 = bitcast<f32>(albedo_maps[r + 5u]);
    let m2 = bitcast<f32>(albedo_maps[r + 6u]);
    let m3 = bitcast<f32>(albedo_maps[r + 7u]);
    let m4 = bitcast<f32>(albedo_maps[r + 8u]);
    let m5 = bitcast<f32>(albedo_maps[r + 9u]);
    let uv = vec2<f32>(m0 * uv_in.x + m1 * uv_in.y + m2, m3 * uv_in.x + m4 * uv_in.y + m5);
    let size = vec2<f32>(f32(albedo_maps[r + 1u]), f32(albedo_maps[r + 2u]));
    if ((albedo_maps[r + 3u] >> 4u) & 1u) == 1u {
        let t = clamp(floor(uv * size), vec2<f32>(-ALBEDO_TEXEL_LIMIT), vec2<f32>(ALBEDO_TEXEL_LIMIT));
        return albedo_texel(r, i32(t.x), i32(t.y));
    }
    // Texel centres at half-integers: x = uW − ½.
    let xy = clamp(uv * size - 0.5, vec2<f32>(-ALBEDO_TEXEL_LIMIT), vec2<f32>(ALBEDO_TEXEL_LIMIT));
    let x0 = floor(xy);
    let f = xy - x0;
    let i = i32(x0.x);
    let j = i32(x0.y);
    let top = albedo_texel(r, i, j) * (1.0 - f.x) + albedo_texel(r, i + 1, j) * f.x;
    let bottom = albedo_texel(r, i, j + 1) * (1.0 - f.x) + albedo_texel(r, i + 1, j + 1) * f.x;
    return top * (1.0 - f.y) + bottom * f.y;
}

// ρ = factor · T(M·uv), or the factor alone where `map_plus_one` is 0 (no map).
fn albedo_at(factor: vec3<f32>, map_plus_one: u32, uv: vec2<f32>) -> vec3<f32> {
    if map_plus_one == 0u {
        return factor;
    }
    return factor * albedo_map_sample(map_plus_one - 1u, uv);
}
