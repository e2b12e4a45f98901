// Probe mode of the pass interface v1 (docs/pass-interface-v1.md, "Probes"): composed in place
// of the no-op `probe` when the lab or `ssgi check --probe X,Y` asks what the estimator did at
// one pixel. Only the thread of that pixel writes, so the records come in the shader's own
// order, the same on every run.

struct InterfaceProbeRecord {
    // (tag, 0, 0, 0): PROBE_SAMPLE, PROBE_HORIZON, PROBE_LIGHT, or a shader's own number.
    tag: vec4<u32>,
    a: vec4<f32>,
    b: vec4<f32>,
}

struct InterfaceProbe {
    // (x, y): the probed pixel; z: the records made so far (those past the array's end are
    // counted, not kept).
    at: vec4<u32>,
    records: array<InterfaceProbeRecord>,
}

@group(0) @binding(9) var<storage, read_write> probe_log: InterfaceProbe;

fn probe(pixel: vec2<u32>, tag: u32, a: vec4<f32>, b: vec4<f32>) {
    if any(pixel != probe_log.at.xy) {
        return;
    }
    let i = probe_log.at.z;
    if i < arrayLength(&probe_log.records) {
        probe_log.records[i] = InterfaceProbeRecord(vec4<u32>(tag, 0u, 0u, 0u), a, b);
    }
    probe_log.at.z = i + 1u;
}
