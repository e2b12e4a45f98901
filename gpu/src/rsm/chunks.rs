//! VPLs copied into a uniform buffer, [`VPL_CHUNK`] slots per chunk, for the passes whose
//! workgroups all read the same VPL at the same step (`shaders/common/vpl_chunk.wgsl`): the
//! shooting's splats, whose workgroups lie in one tile, and the multi-resolution patches'
//! shading, which loops over every VPL.
//!
//! Why: a storage read is a load per invocation; a uniform read at an index the whole
//! workgroup shares is what a GPU's constant cache broadcasts. On lavapipe (Mesa 22.3's
//! gallivm, `emit_load_mem`) a storage read is a loop over the eight lanes with a branch per
//! lane for every component, a uniform read eight loads without a branch (`emit_load_ubo`).
//! The shooting's splats read about ten VPL values per (pixel, VPL) pair; through storage
//! they made it 20 times slower than its CPU twin on lavapipe (the Cornell box at 512²:
//! 13.5 s; 3.6 s through chunks, the same bits). A uniform binding holds at most 64 KiB
//! (WebGPU's default `max_uniform_buffer_binding_size`), so the VPLs are cut into chunks of
//! 1 024, one dispatch each, the sum carried from one dispatch to the next in order: the
//! same sum, in the same order, as one loop over all of them.

use super::GpuTexels;
use crate::compute::Bindings;
use crate::context::GpuContext;
use crate::upload;

/// Slots per chunk: `VPL_CHUNK` of `shaders/common/vpl_chunk.wgsl`.
pub const VPL_CHUNK: u32 = 1024;

/// Bytes of one of a chunk's four arrays (a vec4 per slot).
const ARRAY_BYTES: u64 = VPL_CHUNK as u64 * 16;

/// Bytes of one chunk: positions, normals, fluxes and rectangles.
pub const CHUNK_BYTES: u64 = 4 * ARRAY_BYTES;

// A chunk fits WebGPU's default uniform binding size, which every adapter offers.
const _: () = assert!(CHUNK_BYTES <= 65536);

/// The VPLs of `slots` slots in chunks, in one uniform buffer.
pub struct VplChunks {
    pub buffer: wgpu::Buffer,
    /// How many chunks: at least one, so that a pass over no VPLs still runs (and writes
    /// its image) once.
    pub count: u32,
    /// Per chunk its `part` uniform: (index, 1 where it is the last, 0, 0).
    parts: Vec<wgpu::Buffer>,
}

impl VplChunks {
    /// Record the copies of `texels`' first `slots` positions, normals and fluxes, and of
    /// `rects` (a vec4 per slot) where given, into chunks; the slots past `slots` (and the
    /// rectangles when none are given) stay zero.
    pub fn record(
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        texels: &GpuTexels,
        rects: Option<&wgpu::Buffer>,
        slots: u32,
    ) -> VplChunks {
        let count = slots.div_ceil(VPL_CHUNK).max(1);
        let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("rsm_vpl_chunks"),
            size: count as u64 * CHUNK_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sources = [
            Some(&texels.position),
            Some(&texels.normal),
            Some(&texels.flux),
            rects,
        ];
        for c in 0..count {
            let first = c * VPL_CHUNK;
            let n = (slots - first.min(slots)).min(VPL_CHUNK) as u64;
            if n == 0 {
                continue;
            }
            for (a, source) in sources.iter().enumerate() {
                if let Some(source) = source {
                    encoder.copy_buffer_to_buffer(
                        source,
                        first as u64 * 16,
                        &buffer,
                        c as u64 * CHUNK_BYTES + a as u64 * ARRAY_BYTES,
                        n * 16,
                    );
                }
            }
        }
        let parts = (0..count)
            .map(|c| upload::uniform(ctx, "rsm_vpl_part", &[c, (c + 1 == count) as u32, 0, 0]))
            .collect();
        VplChunks {
            buffer,
            count,
            parts,
        }
    }

    /// Chunk `c` and its `part` added to a dispatch's bindings (`chunk`, `part`).
    pub fn bind<'a>(&'a self, bindings: Bindings<'a>, c: u32) -> Bindings<'a> {
        bindings
            .buffer_range("chunk", &self.buffer, self.offset(c), CHUNK_BYTES)
            .buffer("part", &self.parts[c as usize])
    }

    /// The byte offset of chunk `c`: bind `CHUNK_BYTES` from it.
    fn offset(&self, c: u32) -> u64 {
        c as u64 * CHUNK_BYTES
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The WGSL chunk is the one these offsets describe: VPL_CHUNK slots, four vec4 arrays.
    #[test]
    fn the_shader_declares_the_same_chunk() {
        let wgsl = crate::shaders::VPL_CHUNK;
        assert!(wgsl.contains(&format!("const VPL_CHUNK: u32 = {VPL_CHUNK}u;")));
        let arrays = wgsl.matches("array<vec4<f32>, VPL_CHUNK>").count();
        assert_eq!(arrays as u64 * ARRAY_BYTES, CHUNK_BYTES);
    }
}
