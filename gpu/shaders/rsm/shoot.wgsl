// VPL shooting: twin of ssgi_reference::rsm::shoot::shoot, in three entry points that run in
// one submission after the VPL selection (rsm/vpls.wgsl), with nothing read back:
//
// - `splat_rects`: each VPL slot's screen rectangle (rsm::shoot::splat_rects): the bounds of
//   the projected corners of the cube of half side r about the VPL, clamped to the image,
//   inclusive, as exact f32 integers (x0, y0, x1, y1); the whole image without a cut-off or
//   where a corner lies behind the eye; empty (x0 > x1) off screen or for a slot that
//   reflects nothing (the selection writes zero flux there; the reference drops it).
// - `tile_bounds`: per 16×16-pixel tile the bounding box of its pixels' surface points (for
//   the 3D volume, `params.splat.y` = 1).
// - `tile_masks`: per tile a bit mask of the VPLs whose rectangle meets it
//   (rsm::shoot::tile_masks), one word of 32 VPLs per invocation; with the 3D volume, only
//   those whose cut-off sphere also meets the tile's box (conservative: a pixel inside the
//   sphere has its box meet it), so that whole tiles outside the sphere cost nothing.
// - `main`: each pixel visits its tile's set bits in ascending order, so the sum runs over
//   the VPLs in index order as the reference's, and adds E_p where the rectangle covers it.
//   With the 3D volume, only where |x − p|² ≤ r² (ShootSettings::reach); with occlusion
//   steps, only where the segment to the VPL passes in front of the depth buffer
//   (common/rsm_occlusion.wgsl). The work is the
//   splats' area, as for rasterized splats with additive blending, but the sum's order is
//   fixed, so the image is the reference's up to rounding.

// Same as ssgi_reference::rsm::shoot::TILE.
const TILE: u32 = 16u;

@group(0) @binding(0) var<uniform> params: RsmShootParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> rsm_position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> rsm_normal: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> rsm_flux: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> rects: array<vec4<f32>>;
// Per tile `params.counts.y` words: bit b of word w is VPL 32w + b.
@group(0) @binding(8) var<storage, read_write> tile_mask: array<u32>;
// Per tile two vec4: (lowest corner, 1 where the tile covers a surface, else 0), (highest).
@group(0) @binding(9) var<storage, read_write> tile_box: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> radiance: array<vec4<f32>>;

// Slot v = 64 y + x (dispatched over 64 × ⌈slots / 64⌉).
@compute @workgroup_size(8, 8)
fn splat_rects(@builtin(global_invocation_id) id: vec3<u32>) {
    let v = 64u * id.y + id.x;
    if v >= params.counts.x {
        return;
    }
    let w = params.image.z;
    let h = params.image.w;
    let full = vec4<f32>(0.0, 0.0, w - 1.0, h - 1.0);
    let empty = vec4<f32>(1.0, 1.0, 0.0, 0.0);
    if all(rsm_flux[v].xyz == vec3<f32>(0.0)) {
        rects[v] = empty;
        return;
    }
    let r = params.splat.x;
    if r == 0.0 {
        rects[v] = full;
        return;
    }
    let view_proj = params.view_proj;
    let p = rsm_position[v].xyz;
    var lo = vec2<f32>(3.40282347e38);
    var hi = vec2<f32>(-3.40282347e38);
    for (var k = 0u; k < 8u; k++) {
        let corner = p + vec3<f32>(
            select(-r, r, (k & 1u) != 0u),
            select(-r, r, (k & 2u) != 0u),
            select(-r, r, (k & 4u) != 0u),
        );
        let c = view_proj * vec4<f32>(corner, 1.0);
        if c.w <= 1e-6 {
            rects[v] = full;
            return;
        }
        let q = vec2<f32>((c.x / c.w * 0.5 + 0.5) * w, (0.5 - c.y / c.w * 0.5) * h);
        lo = min(lo, q);
        hi = max(hi, q);
    }
    if hi.x < 0.0 || hi.y < 0.0 || lo.x >= w || lo.y >= h {
        rects[v] = empty;
        return;
    }
    let top = vec2<f32>(w - 1.0, h - 1.0);
    rects[v] = vec4<f32>(min(floor(max(lo, vec2<f32>(0.0))), top), min(floor(max(hi, vec2<f32>(0.0))), top));
}

// One tile (x, y) of the tile boxes.
@compute @workgroup_size(8, 8)
fn tile_bounds(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(params.image.zw);
    if id.x >= params.counts.z || id.y >= params.counts.w {
        return;
    }
    var lo = vec3<f32>(3.40282347e38);
    var hi = vec3<f32>(-3.40282347e38);
    var covered = 0.0;
    let first = id.xy * TILE;
    let last = min(first + vec2<u32>(TILE), size);
    for (var y = first.y; y < last.y; y++) {
        for (var x = first.x; x < last.x; x++) {
            let pd = load_f32x4(gbuffer_position, vec2<i32>(vec2<u32>(x, y)));
            if pd.w > 0.0 {
                let w = world_point(pd.xyz);
                lo = min(lo, w);
                hi = max(hi, w);
                covered = 1.0;
            }
        }
    }
    let t = id.y * params.counts.z + id.x;
    tile_box[2u * t] = vec4<f32>(lo, covered);
    tile_box[2u * t + 1u] = vec4<f32>(hi, 0.0);
}

// One word (x: word, y: tile) of the tile masks.
@compute @workgroup_size(8, 8)
fn tile_masks(@builtin(global_invocation_id) id: vec3<u32>) {
    let words = params.counts.y;
    let tiles = params.counts.z * params.counts.w;
    if id.x >= words || id.y >= tiles {
        return;
    }
    let tx = id.y % params.counts.z;
    let ty = id.y / params.counts.z;
    let volume = params.splat.y != 0.0;
    let lo = tile_box[2u * id.y];
    let hi = tile_box[2u * id.y + 1u].xyz;
    if volume && lo.w == 0.0 {
        // No surface in the tile: nothing to splat onto.
        tile_mask[id.y * words + id.x] = 0u;
        return;
    }
    // The sphere test of the box, with a margin for the rounding of the pixels' own test.
    let r2 = params.splat.x * params.splat.x * 1.00001;
    var bits = 0u;
    for (var b = 0u; b < 32u; b++) {
        let v = 32u * id.x + b;
        if v >= params.counts.x {
            break;
        }
        let r = vec4<u32>(rects[v]);
        let empty = r.x > r.z || r.y > r.w;
        if !empty && r.x / TILE <= tx && tx <= r.z / TILE && r.y / TILE <= ty && ty <= r.w / TILE {
            let p = rsm_position[v].xyz;
            let q = clamp(p, lo.xyz, hi) - p;
            if !volume || dot(q, q) <= r2 {
                bits |= 1u << b;
            }
        }
    }
    tile_mask[id.y * words + id.x] = bits;
}

// The splats' chunk of VPLs (common/vpl_chunk.wgsl), one per dispatch of `main`.
@group(0) @binding(11) var<uniform> chunk: VplChunk;
// (the chunk's index, 1 where it is the last, 0, 0).
@group(0) @binding(12) var<uniform> part: vec4<u32>;

// One pixel's sum over the VPLs of one chunk, added to what the chunks before it left in
// `radiance` (xyz: the irradiance so far), and turned into radiance after the last chunk. The
// pixel's tile comes from its workgroup (8×8 inside a 16×16 tile), so that every invocation
// of the workgroup reads the same mask word and the same VPL at each step: the reads are
// uniform.
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(workgroup_id) group: vec3<u32>) {
    let size = vec2<u32>(params.image.zw);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let k = id.y * size.x + id.x;
    let last = part.y != 0u;
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    if pd.w <= 0.0 {
        if last {
            radiance[k] = vec4<f32>(0.0);
        }
        return;
    }
    let x = world_point(pd.xyz);
    let n = world_normal(load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz);
    let px = vec2<f32>(id.xy);
    let words = params.counts.y;
    let tile = (group.y * 8u / TILE) * params.counts.z + group.x * 8u / TILE;
    let volume = params.splat.y != 0.0;
    let radius = params.splat.x;
    let steps = u32(params.splat.z);
    let size_f = params.image.zw;
    var e = vec3<f32>(0.0);
    if part.x > 0u {
        e = radiance[k].xyz;
    }
    let first = part.x * (VPL_CHUNK / 32u);
    let end = min(first + VPL_CHUNK / 32u, words);
    for (var word = first; word < end; word++) {
        var bits = tile_mask[tile * words + word];
        while bits != 0u {
            let b = 32u * (word - first) + countTrailingZeros(bits);
            bits &= bits - 1u;
            let r = chunk.rect[b];
            if px.x >= r.x && px.x <= r.z && px.y >= r.y && px.y <= r.w {
                let p = chunk.position[b].xyz;
                let d = x - p;
                if !volume || dot(d, d) <= radius * radius {
                    let light = pixel_light_of(p, chunk.normal[b].xyz, chunk.flux[b].xyz, x, n);
                    if rsm_counts(light, x, p, params.view_proj, size_f, steps) {
                        e += light;
                    }
                }
            }
        }
    }
    if last {
        let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
        radiance[k] = vec4<f32>(albedo * (1.0 / PI) * e, 0.0);
    } else {
        radiance[k] = vec4<f32>(e, 0.0);
    }
}
