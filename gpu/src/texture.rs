//! Base-colour maps on the GPU: twin of `ssgi_reference::scene::texture`.
//!
//! The maps are read from one storage buffer of u32 words rather than from sampled textures,
//! so that the shader applies the reference's rule (wrap, nearest or bilinear at LOD 0, sRGB
//! decoded per texel before filtering) step by step instead of a hardware sampler whose filter
//! weights have a few bits of precision (`shaders/common/texture.wgsl`). `albedo_maps` holds
//!
//! - words 0..256: the reference's [`SRGB_TO_LINEAR`] table (f32 bits: the same 256 values the
//!   CPU decodes with);
//! - then [`MAP_WORDS`] words per map: the word of its image's first texel, width, height,
//!   flags (wrap_s | wrap_t << 2 | nearest << 4), the transform's six f32, two unused words;
//! - then every image's texels, one word each: the 8-bit sRGB codes r | g << 8 | b << 16 |
//!   a << 24, row-major.

use ssgi_reference::scene::Mesh;
use ssgi_reference::scene::texture::{Filter, SRGB_TO_LINEAR};

use crate::context::GpuContext;
use crate::upload;

/// Words per map record after the sRGB table.
pub const MAP_WORDS: usize = 12;

/// The words of `albedo_maps` for `mesh` (the table alone when it has no maps).
pub fn map_words(mesh: &Mesh) -> Vec<u32> {
    let table = SRGB_TO_LINEAR.len();
    let texels: usize = mesh.images.iter().map(|i| i.texels.len()).sum();
    let mut words: Vec<u32> = Vec::with_capacity(table + MAP_WORDS * mesh.maps.len() + texels);
    words.extend(SRGB_TO_LINEAR.iter().map(|v| v.to_bits()));
    // Each image's first word, after the table and the records.
    let mut first = Vec::with_capacity(mesh.images.len());
    let mut next = (table + MAP_WORDS * mesh.maps.len()) as u32;
    for image in &mesh.images {
        first.push(next);
        next += image.width * image.height;
    }
    for map in &mesh.maps {
        let image = &mesh.images[map.image as usize];
        let nearest = (map.filter == Filter::Nearest) as u32;
        words.extend([
            first[map.image as usize],
            image.width,
            image.height,
            map.wrap_s.code() | map.wrap_t.code() << 2 | nearest << 4,
        ]);
        words.extend(map.transform.map(f32::to_bits));
        words.extend([0, 0]);
    }
    for image in &mesh.images {
        words.extend(image.texels.iter().map(|t| u32::from_le_bytes(*t)));
    }
    words
}

/// Upload a mesh's maps once, for every pass that reads the albedo of a surface point.
pub fn upload(ctx: &GpuContext, mesh: &Mesh) -> wgpu::Buffer {
    upload::storage(ctx, "albedo_maps", &map_words(mesh))
}
