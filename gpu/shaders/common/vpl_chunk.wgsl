// VPLs read through a uniform buffer, VPL_CHUNK at a time (twin of ssgi_gpu::rsm::chunks): the
// passes whose workgroups all read the same VPL in the same step (the shooting's tiles, the
// multi-resolution patches' loop over every VPL) bind one chunk per dispatch and read it
// here. A uniform read at an index every invocation shares is what a GPU's constant cache
// broadcasts; on lavapipe it is eight loads without a branch, where a storage read loops over
// the lanes with a branch per lane and component.
//
// Chunk c holds slots c·VPL_CHUNK … (c + 1)·VPL_CHUNK − 1: their positions, normals, fluxes
// (xyz, as the storage buffers rsm_position, rsm_normal and rsm_flux hold them) and, for
// the shooting, their splat rectangles (rsm/shoot.wgsl); slots past the last VPL are zero.

const VPL_CHUNK: u32 = 1024u;

struct VplChunk {
    position: array<vec4<f32>, VPL_CHUNK>,
    normal: array<vec4<f32>, VPL_CHUNK>,
    flux: array<vec4<f32>, VPL_CHUNK>,
    rect: array<vec4<f32>, VPL_CHUNK>,
}
