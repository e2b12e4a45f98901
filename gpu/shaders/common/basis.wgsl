// Orthonormal basis (t, b) with t x b = n for a unit n: Duff et al., JCGT 6(1), 2017.
// Twin of ssgi_reference::sampling::orthonormal_basis.
fn basis_t(n: vec3<f32>) -> vec3<f32> {
    let sign = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    return vec3<f32>(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
}

fn basis_b(n: vec3<f32>) -> vec3<f32> {
    let sign = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    return vec3<f32>(b, sign + n.y * n.y * a, -n.y);
}

// The basis about n turned by an angle about n (twin of sampling::TurnedBasis): a kernel
// vector k maps to t (k.x cos − k.y sin) + b (k.x sin + k.y cos) + n k.z.
struct TurnedBasis {
    t: vec3<f32>,
    b: vec3<f32>,
    n: vec3<f32>,
    sin_a: f32,
    cos_a: f32,
}

fn turned_basis(n: vec3<f32>, angle: f32) -> TurnedBasis {
    return TurnedBasis(basis_t(n), basis_b(n), n, sin(angle), cos(angle));
}

fn turned_apply(f: TurnedBasis, k: vec4<f32>) -> vec3<f32> {
    let l = vec2<f32>(k.x * f.cos_a - k.y * f.sin_a, k.x * f.sin_a + k.y * f.cos_a);
    return f.t * l.x + f.b * l.y + f.n * k.z;
}
