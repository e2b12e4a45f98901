// The truths' hemisphere samples, in the frame (t, b, n) of basis.wgsl: twins of
// ssgi_reference::sampling. With u1, u2 uniform in [0, 1):
//   cosine-distributed (Malley): r = √u1, φ = 2π u2, (r cos φ, r sin φ, √(1 − u1));
//   uniform:                     z = u1,  r = √(1 − z²), (r cos φ, r sin φ, z).

const SAMPLE_TAU: f32 = 6.28318530717958647692;

fn cosine_hemisphere(u1: f32, u2: f32) -> vec3<f32> {
    let rad = sqrt(u1);
    return vec3<f32>(rad * cos(SAMPLE_TAU * u2), rad * sin(SAMPLE_TAU * u2), sqrt(max(1.0 - u1, 0.0)));
}

fn uniform_hemisphere(u1: f32, u2: f32) -> vec3<f32> {
    let rad = sqrt(max(1.0 - u1 * u1, 0.0));
    return vec3<f32>(rad * cos(SAMPLE_TAU * u2), rad * sin(SAMPLE_TAU * u2), u1);
}
