// Motion vectors: twin of ssgi_reference::temporal::reprojection (see it for the equations).
// Per covered pixel, its surface point x = V^-1 p moved by its object's displacement D into
// the previous frame, projected by the previous camera: the motion m = q' - pixel centre, the
// previous linear depth d' and the previous view-space normal n' = V' N V^-1 n.

struct ReprojectionParams {
    inv_view: mat4x4<f32>,
    prev_view: mat4x4<f32>,
    prev_view_proj: mat4x4<f32>,
    size: vec4<u32>,
}

// D and N (xyz columns of a mat4) per object index; index 0 is the static mesh (I).
struct ObjectMotion {
    displacement: mat4x4<f32>,
    normal: mat4x4<f32>,
}

const NO_PRIMITIVE: u32 = 0xffffffffu;

@group(0) @binding(0) var<uniform> params: ReprojectionParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
// The G-buffer's primitive id per pixel, row-major.
@group(0) @binding(3) var<storage, read> prim: array<u32>;
// Per triangle its object's index + 1 (0: static).
@group(0) @binding(4) var<storage, read> object_of: array<u32>;
@group(0) @binding(5) var<storage, read> objects: array<ObjectMotion>;
// Two vec4 per pixel: (m.x, m.y, d', 0) and (n', 0); zero where there is no history.
@group(0) @binding(6) var<storage, read_write> reprojection: array<vec4<f32>>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let w = params.size.x;
    if id.x >= w || id.y >= params.size.y {
        return;
    }
    let k = id.y * w + id.x;
    reprojection[2u * k] = vec4<f32>(0.0);
    reprojection[2u * k + 1u] = vec4<f32>(0.0);
    let t = prim[k];
    if t == NO_PRIMITIVE {
        return;
    }
    var object = 0u;
    if t < arrayLength(&object_of) {
        object = object_of[t];
    }
    if object >= arrayLength(&objects) {
        object = 0u;
    }
    let motion = objects[object];
    let p = load_f32x4(gbuffer_position, vec2<i32>(id.xy)).xyz;
    let n = load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz;
    let x = (params.inv_view * vec4<f32>(p, 1.0)).xyz;
    let x_prev = (motion.displacement * vec4<f32>(x, 1.0)).xyz;
    let c = params.prev_view_proj * vec4<f32>(x_prev, 1.0);
    if c.w <= 0.0 {
        return;
    }
    let size = vec2<f32>(params.size.zw);
    let q = vec2<f32>((c.x / c.w + 1.0) * 0.5 * size.x, (1.0 - c.y / c.w) * 0.5 * size.y);
    let centre = vec2<f32>(id.xy) + vec2<f32>(0.5);
    let to_world = mat3x3<f32>(params.inv_view[0].xyz, params.inv_view[1].xyz, params.inv_view[2].xyz);
    let nm = mat3x3<f32>(motion.normal[0].xyz, motion.normal[1].xyz, motion.normal[2].xyz);
    let prev_rot = mat3x3<f32>(params.prev_view[0].xyz, params.prev_view[1].xyz, params.prev_view[2].xyz);
    var n_prev = prev_rot * (nm * (to_world * n));
    let len = length(n_prev);
    if len > 0.0 {
        n_prev = n_prev / len;
    }
    let depth = -(params.prev_view * vec4<f32>(x_prev, 1.0)).z;
    reprojection[2u * k] = vec4<f32>(q - centre, depth, 0.0);
    reprojection[2u * k + 1u] = vec4<f32>(n_prev, 0.0);
}
