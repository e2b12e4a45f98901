//! The WGSL pcg4d against the Rust one, bit for bit, on a million inputs; and the sample-
//! pattern upload that later passes use, round-tripped.

mod parity;

use ssgi::gpu::hash::pcg4d_gpu;
use ssgi::gpu::readback::read_buffer;
use ssgi::gpu::upload;
use ssgi::reference::hash::pcg4d;

/// A million inputs covering pixel-like, sample-like and extreme values.
fn inputs() -> Vec<[u32; 4]> {
    let mut v: Vec<[u32; 4]> = (0..1_000_000u32)
        .map(|i| [i % 1024, i / 1024, i.wrapping_mul(2_654_435_761), i >> 7])
        .collect();
    v.extend([
        [u32::MAX; 4],
        [0; 4],
        [u32::MAX, 0, u32::MAX, 0],
        [0x8000_0000; 4],
    ]);
    v
}

#[test]
fn wgsl_pcg4d_matches_rust_bit_for_bit() {
    let ctx = parity::gpu();
    let inputs = inputs();
    let gpu = pcg4d_gpu(&ctx, &inputs).unwrap();
    assert_eq!(gpu.len(), inputs.len());
    let differ = mismatches(&inputs, &gpu, pcg4d);
    assert!(
        differ.is_empty(),
        "{} of {} hashes differ; first at input {:?}: GPU {:?}, CPU {:?}",
        differ.len(),
        inputs.len(),
        inputs[differ[0]],
        gpu[differ[0]],
        pcg4d(inputs[differ[0]])
    );
    // Mutation check through the same comparison: against a reference with one shift changed
    // (16 → 15, one operation of drift), the GPU's hashes must differ almost everywhere.
    let wrong = |v: [u32; 4]| {
        let mut h = pcg4d(v);
        h[0] ^= h[0] >> 15;
        h
    };
    let caught = mismatches(&inputs, &gpu, wrong).len();
    assert!(
        caught > inputs.len() * 99 / 100,
        "a drifted hash must not match: {caught} of {} differ",
        inputs.len()
    );
}

/// The inputs whose GPU hash differs from `reference`'s.
fn mismatches(
    inputs: &[[u32; 4]],
    gpu: &[[u32; 4]],
    reference: impl Fn([u32; 4]) -> [u32; 4],
) -> Vec<usize> {
    (0..inputs.len())
        .filter(|&k| gpu[k] != reference(inputs[k]))
        .collect()
}

#[test]
fn sample_patterns_upload_unchanged() {
    let ctx = parity::gpu();
    // A kernel as a later pass will upload it: vec4s computed once in Rust.
    let kernel: Vec<[f32; 4]> = (0..64)
        .map(|k| {
            let h = pcg4d([k, 0, 0, 5]).map(ssgi::reference::hash::unit_float);
            [
                h[0] * 2.0 - 1.0,
                h[1] * 2.0 - 1.0,
                h[2],
                f32::from_bits(0x7f7f_ffff),
            ]
        })
        .collect();
    let buffer = upload::storage(&ctx, "test_kernel", &kernel);
    let back: Vec<[f32; 4]> = read_buffer(&ctx, &buffer, kernel.len()).unwrap();
    let bits = |v: &[[f32; 4]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back), bits(&kernel));
}
