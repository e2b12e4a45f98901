// VPL selection: twin of ssgi_reference::rsm::shoot::select_vpls. One thread per map block
// (stride × stride texels, fewer in the last row and column), looping over the views: the
// block's texel is picked by pcg4d(bx, by, view, 0x5407) among the block's own w × h texels
// and its flux multiplied by w·h, so that the VPLs' sum estimates the sum over every texel.
// Every block writes its own slot, view by view and row by row; a slot whose texel reflects
// nothing keeps zero flux, and what reads the slots passes it over (the reference drops it:
// the others keep their order, so sums over the VPLs run in the same order).

struct RsmVplParams {
    /// Side of every map, texels.
    size: u32,
    stride: u32,
    /// Blocks per map side: ⌈size / stride⌉.
    blocks: u32,
    view_count: u32,
}

@group(0) @binding(0) var<uniform> params: RsmVplParams;
@group(0) @binding(1) var<storage, read> rsm_position: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> rsm_normal: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> rsm_flux: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> vpl_position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> vpl_normal: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> vpl_flux: array<vec4<f32>>;

// An index in 0..n from the hash's top 16 bits (rsm::shoot::pick; its low bits are not uniform).
fn pick(h: u32, n: u32) -> u32 {
    return ((h >> 16u) * n) >> 16u;
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = params.size;
    let b = params.blocks;
    if id.x >= b || id.y >= b {
        return;
    }
    let s = params.stride;
    // The block's own extent (rsm::shoot::block_extent).
    let w = min(s, n - id.x * s);
    let hgt = min(s, n - id.y * s);
    for (var v = 0u; v < params.view_count; v++) {
        let h = pcg4d(vec4<u32>(id.x, id.y, v, 0x5407u));
        let x = id.x * s + pick(h.x, w);
        let y = id.y * s + pick(h.y, hgt);
        let t = v * n * n + y * n + x;
        let slot = v * b * b + id.y * b + id.x;
        vpl_position[slot] = rsm_position[t];
        vpl_normal[slot] = rsm_normal[t];
        vpl_flux[slot] = vec4<f32>(rsm_flux[t].xyz * f32(w * hgt), 0.0);
    }
}
