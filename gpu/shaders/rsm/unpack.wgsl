// Resident RSM maps whose side n is not a multiple of 16 texels: a texture-to-buffer copy
// writes rows of `pitch` texels (256-byte aligned), this pass packs them into rows of n, map
// after map, bit for bit (u32 words, so that no float is touched).
//
//   packed[(v·n + y)·n + x] = padded[(v·n + y)·pitch + x]

struct UnpackParams {
    n: u32,
    pitch: u32,
    views: u32,
    pad: u32,
}

@group(0) @binding(0) var<uniform> params: UnpackParams;
@group(0) @binding(1) var<storage, read> padded: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read_write> packed: array<vec4<u32>>;

// x: texel in the row; y: row of all maps, v·n + y.
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.n || id.y >= params.n * params.views {
        return;
    }
    packed[id.y * params.n + id.x] = padded[id.y * params.pitch + id.x];
}
