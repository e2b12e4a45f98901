// Screen-space helpers of the AO passes: twin of ssgi_reference::ao (Projection, tile_index).
// G-buffer textures hold f32 bit patterns in Rgba32Uint texels (see gpu/src/gbuffer.rs);
// a pixel is covered when its linear depth (position.w) is positive.

fn load_f32x4(t: texture_2d<u32>, p: vec2<i32>) -> vec4<f32> {
    return bitcast<vec4<f32>>(textureLoad(t, p, 0));
}

// Pixel coordinates (x right, y down) of a view-space point in front of the camera.
// proj = (p00, p11, width, height).
fn to_pixel(proj: vec4<f32>, v: vec3<f32>) -> vec2<f32> {
    let inv = 1.0 / -v.z;
    let ndc = vec2<f32>(proj.x * v.x * inv, proj.y * v.y * inv);
    return vec2<f32>((ndc.x * 0.5 + 0.5) * proj.z, (0.5 - ndc.y * 0.5) * proj.w);
}

// The view-space direction (z = -1) of the ray through pixel coordinates q.
fn pixel_ray(proj: vec4<f32>, q: vec2<f32>) -> vec3<f32> {
    let ndc = vec2<f32>(q.x / proj.z * 2.0 - 1.0, 1.0 - q.y / proj.w * 2.0);
    return vec3<f32>(ndc.x / proj.x, ndc.y / proj.y, -1.0);
}

// The pixel containing pixel coordinates q, or (-1, -1) outside the image.
fn pixel_of(proj: vec4<f32>, q: vec2<f32>) -> vec2<i32> {
    let f = floor(q);
    if f.x >= 0.0 && f.y >= 0.0 && f.x < proj.z && f.y < proj.w {
        return vec2<i32>(f);
    }
    return vec2<i32>(-1, -1);
}

// Half a pixel's worth of depth change on the plane through p with normal n (twin of
// Projection::depth_slope): 0.5 (|dz/dx| + |dz/dy|).
fn depth_slope(proj: vec4<f32>, p: vec3<f32>, n: vec3<f32>) -> f32 {
    let depth = -p.z;
    let np = abs(dot(n, p));
    return depth * depth / np * (abs(n.x) / (proj.z * proj.x) + abs(n.y) / (proj.w * proj.y));
}

// Metres at depth d to pixels.
fn pixels_per_metre(proj: vec4<f32>, depth: f32) -> f32 {
    return proj.y * proj.w * 0.5 / depth;
}

// The 4x4 ordered-dither tile of pattern indices.
fn tile_index(p: vec2<u32>) -> u32 {
    var bayer = array<u32, 16>(0u, 8u, 2u, 10u, 12u, 4u, 14u, 6u, 3u, 11u, 1u, 9u, 15u, 7u, 13u, 5u);
    return bayer[(p.y & 3u) * 4u + (p.x & 3u)];
}
