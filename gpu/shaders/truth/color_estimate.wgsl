// The colour truths' output (environment, bounce): per pixel two vec4, the mean (xyz) and the
// variance of the mean (xyz) of N samples whose sum and sum of squares are given, in f32
// (the CPU sums in f64):  m = Σv / N,  s²/N = max(Σv² − N m², 0) / ((N − 1) N).

@group(0) @binding(2) var<storage, read_write> estimate: array<vec4<f32>>;

fn write_color_estimate(k: u32, sum: vec3<f32>, sum_sq: vec3<f32>, spp: u32) {
    let nf = f32(spp);
    let mean = sum / nf;
    var variance = vec3<f32>(0.0);
    if spp > 1u {
        variance = max((sum_sq - nf * mean * mean) / (nf - 1.0), vec3<f32>(0.0)) / nf;
    }
    estimate[2u * k] = vec4<f32>(mean, 0.0);
    estimate[2u * k + 1u] = vec4<f32>(variance, 0.0);
}

// A pixel no surface covers.
fn write_no_estimate(k: u32) {
    estimate[2u * k] = vec4<f32>(0.0);
    estimate[2u * k + 1u] = vec4<f32>(0.0);
}
