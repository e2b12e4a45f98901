// The environment's radiance towards the world-space unit direction d (twin of
// ssgi_reference::scene::Environment::radiance): φ = atan2(d.x, −d.z), θ = acos(d.y),
// u = φ/2π + ½, v = θ/π, read at the nearest texel (u wraps, v clamps) of the map.
fn environment_radiance(d: vec3<f32>) -> vec3<f32> {
    return environment_texel(d, environment.size.x, environment.size.y, 0u);
}

// The map coordinates (u, v) = (φ/2π + ½, θ/π) of d.
fn environment_coordinates(d: vec3<f32>) -> vec2<f32> {
    let PI = 3.141592653589793;
    let phi = atan2(d.x, -d.z);
    let theta = acos(clamp(d.y, -1.0, 1.0));
    return vec2<f32>(phi * (0.5 / PI) + 0.5, theta * (1.0 / PI));
}

// The nearest texel towards d of a width × height lat-long level whose texels begin at
// `first` in environment.texels (twin of ssgi_reference::scene::LatLong::texel_index).
fn environment_texel(d: vec3<f32>, width: u32, height: u32, first: u32) -> vec3<f32> {
    let uv = environment_coordinates(d);
    let w = i32(width);
    let x = ((i32(floor(uv.x * f32(width))) % w) + w) % w;
    let y = min(u32(floor(uv.y * f32(height))), height - 1u);
    return environment.texels[first + y * width + u32(x)].xyz;
}

// The same level filtered bilinearly between the four texel centres around the map
// coordinates uv = environment_coordinates(d) (twin of
// ssgi_reference::scene::LatLong::bilinear): s = uW − ½, t = vH − ½, x₀ = ⌊s⌋, y₀ = ⌊t⌋,
// f = s − x₀, g = t − y₀, L = (1 − g)[(1 − f) L₀₀ + f L₁₀] + g[(1 − f) L₀₁ + f L₁₁], columns
// wrapping, rows clamped.
fn environment_bilinear(uv: vec2<f32>, width: u32, height: u32, first: u32) -> vec3<f32> {
    // A 1×1 level (a constant sky) is its texel, to the bit.
    if width * height == 1u {
        return environment.texels[first].xyz;
    }
    let s = uv.x * f32(width) - 0.5;
    let t = uv.y * f32(height) - 0.5;
    let x0 = floor(s);
    let y0 = floor(t);
    let f = s - x0;
    let g = t - y0;
    // x₀ ≥ −1 (s ≥ −½), so x₀ + W ≥ 0: no negative operand of %, whose result GLSL leaves
    // undefined.
    let w = i32(width);
    let xa = u32(i32(x0) + w) % width;
    let xb = u32(i32(x0) + 1 + w) % width;
    let ya = u32(clamp(i32(y0), 0, i32(height) - 1));
    let yb = u32(clamp(i32(y0) + 1, 0, i32(height) - 1));
    let l00 = environment.texels[first + ya * width + xa].xyz;
    let l10 = environment.texels[first + ya * width + xb].xyz;
    let l01 = environment.texels[first + yb * width + xa].xyz;
    let l11 = environment.texels[first + yb * width + xb].xyz;
    let top = l00 * (1.0 - f) + l10 * f;
    let bottom = l01 * (1.0 - f) + l11 * f;
    return top * (1.0 - g) + bottom * g;
}
