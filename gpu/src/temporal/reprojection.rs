//! The reprojection pass: twin of `ssgi_reference::temporal::reprojection`.

use glam::{Vec2, Vec3};
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::params::ReprojectionParams;
use ssgi_reference::temporal::reprojection::{Previous, Reprojected, object_table};

use crate::compute::{ComputePass, color_buffer};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::readback::read_buffer;
use crate::{shaders, upload};

pub struct ReprojectionPass {
    pass: ComputePass,
}

impl ReprojectionPass {
    pub fn new(ctx: &GpuContext) -> Result<ReprojectionPass> {
        Self::with_source(ctx, shaders::reprojection())
    }

    /// The pass compiled from another source (the parity tests' mutations).
    #[doc(hidden)]
    pub fn with_source(ctx: &GpuContext, source: String) -> Result<ReprojectionPass> {
        Ok(ReprojectionPass {
            pass: ComputePass::new(ctx, "reprojection", source)?,
        })
    }

    /// The reprojection of every pixel of `gb` (its primitive ids `prim`, row-major) into the
    /// previous frame: a buffer of two vec4 per pixel, (m, d', 0) and (n', 0).
    pub fn run(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        prim: &[u32],
        cam: &CameraMatrices,
        prev: &Previous,
    ) -> Result<wgpu::Buffer> {
        Ok(self.run_timed(ctx, gb, prim, cam, prev, None)?.0)
    }

    /// [`ReprojectionPass::run`] and the pass's time, ms (`timer`'s timestamps where given,
    /// else the wall time from submission to idle; uploads not included).
    pub fn run_timed(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        prim: &[u32],
        cam: &CameraMatrices,
        prev: &Previous,
        timer: Option<&crate::timing::GpuTimer>,
    ) -> Result<(wgpu::Buffer, f64)> {
        let params = upload::uniform(
            ctx,
            "reprojection_params",
            &ReprojectionParams {
                inv_view: cam.inv_view.to_cols_array_2d(),
                prev_view: prev.cam.view.to_cols_array_2d(),
                prev_view_proj: prev.cam.view_proj.to_cols_array_2d(),
                size: [gb.width, gb.height, prev.cam.width, prev.cam.height],
            },
        );
        let objects: Vec<[[f32; 4]; 8]> = object_table(prev)
            .iter()
            .map(|(d, n)| {
                let d = d.to_cols_array_2d();
                let n = glam::Mat4::from_mat3(*n).to_cols_array_2d();
                [d[0], d[1], d[2], d[3], n[0], n[1], n[2], n[3]]
            })
            .collect();
        let prim = upload::storage(ctx, "reprojection_prim", prim);
        let object_of = upload::storage(ctx, "reprojection_object_of", prev.object_of);
        let objects = upload::storage(ctx, "reprojection_objects", &objects);
        let out = color_buffer(ctx, "reprojection", 2 * gb.pixel_count());
        let ms = self
            .pass
            .bind()
            .buffer("params", &params)
            .texture("gbuffer_position", &gb.position)
            .texture("gbuffer_normal", &gb.normal)
            .buffers([
                ("prim", &prim),
                ("object_of", &object_of),
                ("objects", &objects),
                ("reprojection", &out),
            ])
            .dispatch(ctx, gb.width, gb.height, timer)?;
        Ok((out, ms))
    }

    /// [`ReprojectionPass::run`], read back as the reference's type.
    pub fn run_read(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        prim: &[u32],
        cam: &CameraMatrices,
        prev: &Previous,
    ) -> Result<Vec<Reprojected>> {
        let out = self.run(ctx, gb, prim, cam, prev)?;
        Ok(read_reprojection(ctx, &out, gb.pixel_count())?)
    }
}

/// A reprojection buffer of `pixels` pixels as the reference's type.
pub fn read_reprojection(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    pixels: usize,
) -> Result<Vec<Reprojected>> {
    let raw: Vec<[f32; 4]> = read_buffer(ctx, buffer, 2 * pixels)?;
    Ok(raw
        .chunks_exact(2)
        .map(|c| Reprojected {
            motion: Vec2::new(c[0][0], c[0][1]),
            depth: c[0][2],
            normal: Vec3::new(c[1][0], c[1][1], c[1][2]),
        })
        .collect())
}

/// The reference's reprojection as the pass's buffer layout (for feeding the accumulation pass
/// the CPU's own motion vectors).
pub fn upload_reprojection(ctx: &GpuContext, r: &[Reprojected]) -> wgpu::Buffer {
    let raw: Vec<[f32; 4]> = r
        .iter()
        .flat_map(|r| {
            [
                [r.motion.x, r.motion.y, r.depth, 0.0],
                [r.normal.x, r.normal.y, r.normal.z, 0.0],
            ]
        })
        .collect();
    upload::storage(ctx, "reprojection_upload", &raw)
}
crate::compiled_by_new!(ReprojectionPass);
