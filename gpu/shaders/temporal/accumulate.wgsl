// Temporal accumulation: twin of ssgi_reference::temporal::accumulate (see it for the
// steps): reproject the history bilinearly, reject taps whose depth or normal disagree with
// the reprojected point's, clip the history to the current 3x3 neighbourhood's mean +- gamma
// sigma, blend with alpha = max(1 / (n + 1), alpha_min).

struct AccumulateParams {
    size: vec4<u32>,     // (width, height, channels, has history)
    settings: vec4<f32>, // (alpha_min, gamma, depth tolerance, normal threshold)
    flags: vec4<u32>,    // (clip, 0, 0, 0)
}

const MIN_WEIGHT: f32 = 1e-3;

@group(0) @binding(0) var<uniform> params: AccumulateParams;
@group(0) @binding(1) var gbuffer_position: texture_2d<u32>;
// The technique's image this frame: one vec4 per pixel (AO in x, or RGB).
@group(0) @binding(2) var<storage, read> current: array<vec4<f32>>;
// Two vec4 per pixel from the reprojection pass: (m, d', 0), (n', 0).
@group(0) @binding(3) var<storage, read> reprojection: array<vec4<f32>>;
// The previous frame's output, (value, count) per pixel, and its G-buffer.
@group(0) @binding(4) var<storage, read> history: array<vec4<f32>>;
@group(0) @binding(5) var history_position: texture_2d<u32>;
@group(0) @binding(6) var history_normal: texture_2d<u32>;
@group(0) @binding(7) var<storage, read_write> accumulated: array<vec4<f32>>;

fn covered_at(x: i32, y: i32) -> bool {
    return load_f32x4(gbuffer_position, vec2<i32>(x, y)).w > 0.0;
}

// The history's (value, count) at continuous position q for previous depth d' and normal n';
// w of the result < 0 when no tap survives.
fn read_history(q: vec2<f32>, depth: f32, normal: vec3<f32>) -> vec4<f32> {
    if depth <= 0.0 {
        return vec4<f32>(0.0, 0.0, 0.0, -1.0);
    }
    let t = q - vec2<f32>(0.5);
    let base = floor(t);
    let f = t - base;
    let x0 = i32(base.x);
    let y0 = i32(base.y);
    let hw = i32(params.size.x);
    let hh = i32(params.size.y);
    var sum = vec4<f32>(0.0);
    var weight = 0.0;
    for (var dy = 0; dy <= 1; dy++) {
        var wy = 1.0 - f.y;
        if dy == 1 {
            wy = f.y;
        }
        for (var dx = 0; dx <= 1; dx++) {
            var wx = 1.0 - f.x;
            if dx == 1 {
                wx = f.x;
            }
            let x = x0 + dx;
            let y = y0 + dy;
            if x < 0 || y < 0 || x >= hw || y >= hh {
                continue;
            }
            let d = load_f32x4(history_position, vec2<i32>(x, y)).w;
            let n = load_f32x4(history_normal, vec2<i32>(x, y)).xyz;
            let same = d > 0.0 && abs(d - depth) <= params.settings.z * depth
                && dot(n, normal) >= params.settings.w;
            if same {
                let w = wx * wy;
                sum += w * history[u32(y * hw + x)];
                weight += w;
            }
        }
    }
    if weight < MIN_WEIGHT {
        return vec4<f32>(0.0, 0.0, 0.0, -1.0);
    }
    return sum / weight;
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let w = params.size.x;
    let h = params.size.y;
    if id.x >= w || id.y >= h {
        return;
    }
    let k = id.y * w + id.x;
    let i = i32(id.x);
    let j = i32(id.y);
    if !covered_at(i, j) {
        accumulated[k] = vec4<f32>(0.0);
        return;
    }
    let c = current[k].xyz;
    let r = reprojection[2u * k];
    var past = vec4<f32>(0.0, 0.0, 0.0, -1.0);
    if params.size.w == 1u {
        let centre = vec2<f32>(id.xy) + vec2<f32>(0.5);
        past = read_history(centre + r.xy, r.z, reprojection[2u * k + 1u].xyz);
    }
    if past.w < 0.0 {
        accumulated[k] = vec4<f32>(c, 1.0);
        return;
    }
    var hv = past.xyz;
    let n = past.w;
    if params.flags.x == 1u {
        // Mean and standard deviation of the covered 3x3 neighbourhood.
        var sum = vec3<f32>(0.0);
        var sum2 = vec3<f32>(0.0);
        var m = 0.0;
        for (var dy = -1; dy <= 1; dy++) {
            for (var dx = -1; dx <= 1; dx++) {
                let x = i + dx;
                let y = j + dy;
                if x < 0 || y < 0 || x >= i32(w) || y >= i32(h) || !covered_at(x, y) {
                    continue;
                }
                let v = current[u32(y) * w + u32(x)].xyz;
                sum += v;
                sum2 += v * v;
                m += 1.0;
            }
        }
        let mean = sum / m;
        let sigma = sqrt(max(sum2 / m - mean * mean, vec3<f32>(0.0)));
        // Move hv toward the mean until inside mean +- gamma sigma.
        let d = hv - mean;
        var s = 1.0;
        for (var ch = 0u; ch < params.size.z; ch++) {
            let half = params.settings.y * sigma[ch];
            let dc = abs(d[ch]);
            if dc > half {
                s = min(s, half / dc);
            }
        }
        hv = mean + d * s;
    }
    let alpha = max(1.0 / (n + 1.0), params.settings.x);
    accumulated[k] = vec4<f32>(hv + alpha * (c - hv), n + 1.0);
}
