// VPL shooting: twin of ssgi_reference::rsm::shoot::shoot. Each VPL is splatted over its
// screen rectangle (computed once on the CPU, `rects`, as exact f32 integers x0, y0, x1, y1),
// binned into 16×16-pixel tiles (rsm::shoot::tile_lists): a pixel visits only the VPLs whose
// rectangle meets its tile, in index order, and adds E_p where the rectangle covers it. The
// work is the splats' area, as for rasterized splats with additive blending, but the sum's
// order is fixed, so the image is the reference's up to rounding.

// Same as ssgi_reference::rsm::shoot::TILE.
const TILE: u32 = 16u;

@group(0) @binding(0) var<uniform> params: RsmShootParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
@group(0) @binding(2) var gbuffer_normal: texture_2d<u32>;
@group(0) @binding(3) var gbuffer_albedo: texture_2d<u32>;
@group(0) @binding(4) var<storage, read> rsm_position: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> rsm_normal: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> rsm_flux: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> rects: array<vec4<f32>>;
// Per tile: (first entry in tile_vpls, count).
@group(0) @binding(8) var<storage, read> tile_ranges: array<vec2<u32>>;
@group(0) @binding(9) var<storage, read> tile_vpls: array<u32>;
@group(0) @binding(10) var<storage, read_write> radiance: array<vec4<f32>>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(params.image.zw);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let k = id.y * size.x + id.x;
    let pd = load_f32x4(gbuffer_position, vec2<i32>(id.xy));
    if pd.w <= 0.0 {
        radiance[k] = vec4<f32>(0.0);
        return;
    }
    let x = world_point(pd.xyz);
    let n = world_normal(load_f32x4(gbuffer_normal, vec2<i32>(id.xy)).xyz);
    let albedo = load_f32x4(gbuffer_albedo, vec2<i32>(id.xy)).xyz;
    let px = vec2<f32>(id.xy);
    let tile_columns = (size.x + TILE - 1u) / TILE;
    let range = tile_ranges[(id.y / TILE) * tile_columns + id.x / TILE];
    var e = vec3<f32>(0.0);
    for (var i = 0u; i < range.y; i++) {
        let v = tile_vpls[range.x + i];
        let r = rects[v];
        if px.x >= r.x && px.x <= r.z && px.y >= r.y && px.y <= r.w {
            e += pixel_light(v, x, n);
        }
    }
    radiance[k] = vec4<f32>(albedo * (1.0 / PI) * e, 0.0);
}
