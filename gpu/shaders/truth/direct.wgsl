// Ground-truth direct light from the scene's lights on the GPU: twin of
// ssgi_reference::truth::direct (DirectSources::LightsOnly) and ssgi_reference::light:
//
//   L_d(x) = ρ(x)/π Σ_lights E_l V_l,  E_l = I max(0, n·l)/d² (point; spot inside its cone)
//   or E₀ max(0, −n·w) (directional),
//
// V_l from one shadow ray through the BVH, stopping 10⁻⁵ of the distance short of a point
// light, leaving the receiver's own triangle out. Exact light, so no variance.

@group(0) @binding(0) var<uniform> params: TruthParams;
@group(0) @binding(2) var<storage, read> lights: array<LightParams>;
// Per pixel: linear RGB radiance toward the camera.
@group(0) @binding(3) var<storage, read_write> radiance: array<vec4<f32>>;

const PI: f32 = 3.14159265358979323846;
// The largest f32: a ray toward a directional light is unbounded.
const UNBOUNDED: f32 = 3.40282347e38;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = params.image.xy;
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let k = id.y * size.x + id.x;
    let r = truth_receiver(k);
    if !r.covered {
        radiance[k] = vec4<f32>(0.0);
        return;
    }
    let x = r.x;
    let n = r.n;
    let prim = r.prim;
    let ng = r.ng;
    let albedo = r.albedo;
    let origin = offset_origin(x, ng);
    var e = vec3<f32>(0.0);
    for (var i = 0u; i < params.image.z; i++) {
        let light = lights[i];
        var l: vec3<f32>;
        var dist = UNBOUNDED;
        var incident = light.intensity.xyz;
        if light.kind == 2u {
            l = -light.direction.xyz;
        } else {
            let d = light.position.xyz - x;
            dist = length(d);
            l = d / dist;
            incident = light.intensity.xyz / (dist * dist);
            if light.kind == 1u && dot(-l, light.direction.xyz) < light.direction.w {
                continue;
            }
        }
        let cos_theta = dot(n, l);
        if cos_theta <= 0.0 || dot(l, ng) <= 0.0 || all(incident == vec3<f32>(0.0)) {
            continue;
        }
        var tmax = UNBOUNDED;
        if light.kind != 2u {
            tmax = dist * (1.0 - 1e-5);
        }
        if bvh_trace(origin, l, tmax, prim, true).t < 0.0 {
            e += incident * cos_theta;
        }
    }
    radiance[k] = vec4<f32>(albedo / PI * e, 0.0);
}
