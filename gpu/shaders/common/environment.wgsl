// The environment's radiance towards the world-space unit direction d (twin of
// ssgi_reference::scene::Environment::radiance): φ = atan2(d.x, −d.z), θ = acos(d.y),
// u = φ/2π + ½, v = θ/π, read at the nearest texel (u wraps, v clamps).
fn environment_radiance(d: vec3<f32>) -> vec3<f32> {
    let PI = 3.141592653589793;
    let width = environment.size.x;
    let height = environment.size.y;
    let phi = atan2(d.x, -d.z);
    let theta = acos(clamp(d.y, -1.0, 1.0));
    let u = phi * (0.5 / PI) + 0.5;
    let v = theta * (1.0 / PI);
    let w = i32(width);
    let x = ((i32(floor(u * f32(width))) % w) + w) % w;
    let y = min(u32(floor(v * f32(height))), height - 1u);
    return environment.texels[y * width + u32(x)].xyz;
}
