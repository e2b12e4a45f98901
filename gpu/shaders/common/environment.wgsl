// The environment's radiance towards the world-space unit direction d (twin of
// ssgi_reference::scene::Environment::radiance): φ = atan2(d.x, −d.z), θ = acos(d.y),
// u = φ/2π + ½, v = θ/π, read at the nearest texel (u wraps, v clamps) of the map.
fn environment_radiance(d: vec3<f32>) -> vec3<f32> {
    return environment_texel(d, environment.size.x, environment.size.y, 0u);
}

// The nearest texel towards d of a width × height lat-long level whose texels begin at
// `first` in environment.texels (twin of ssgi_reference::scene::LatLong::texel_index).
fn environment_texel(d: vec3<f32>, width: u32, height: u32, first: u32) -> vec3<f32> {
    let PI = 3.141592653589793;
    let phi = atan2(d.x, -d.z);
    let theta = acos(clamp(d.y, -1.0, 1.0));
    let u = phi * (0.5 / PI) + 0.5;
    let v = theta * (1.0 / PI);
    let w = i32(width);
    let x = ((i32(floor(u * f32(width))) % w) + w) % w;
    let y = min(u32(floor(v * f32(height))), height - 1u);
    return environment.texels[first + y * width + u32(x)].xyz;
}
