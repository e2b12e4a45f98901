//! VPL shooting on the GPU: twin of `ssgi_reference::rsm::shoot`, with no CPU work and no
//! readback between the maps and the image. The selection (`shaders/rsm/vpls.wgsl`) writes
//! one slot per map block, zero flux where its texel reflects nothing; the splat rectangles,
//! the tile masks and the splats are three entry points of `shaders/rsm/shoot.wgsl`. All are
//! recorded into the caller's [`Submission`]; [`RsmPass::select_vpls`] and
//! [`RsmPass::splat_lists`] read the intermediate results back for the parity tests.

use glam::Vec3;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::image::ColorImage;
use ssgi_reference::params::{RsmShootParams, RsmVplParams};
use ssgi_reference::rsm::shoot::{ShootSettings, TILE, mask_words};
use ssgi_reference::rsm::{RsmSettings, RsmTexel};

use super::chunks::VplChunks;
use super::{GpuTexels, RsmPass};
use crate::compute::{Dispatch, color_buffer, read_color};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::readback::read_buffer;
use crate::submission::Submission;
use crate::upload;

/// VPLs in GPU buffers: `slots` of them, some of zero flux (passed over by what reads them).
pub struct GpuVpls {
    pub texels: GpuTexels,
    pub slots: u32,
}

/// What [`RsmPass::record_shoot`] leaves on the GPU once its submission has run.
pub struct ShootBuffers {
    /// The indirect radiance, a vec4 per pixel.
    pub radiance: wgpu::Buffer,
    /// Per slot its rectangle (x0, y0, x1, y1) as f32.
    pub rects: wgpu::Buffer,
    /// Per tile [`mask_words`] words.
    pub masks: wgpu::Buffer,
}

impl RsmPass {
    /// Record the selection of one VPL per map block of every view of `maps` (twin of
    /// `rsm::shoot::select_vpls`, which drops the slots this keeps with zero flux).
    pub fn record_select_vpls(
        &self,
        ctx: &GpuContext,
        sub: &mut Submission,
        maps: &GpuTexels,
        s: &RsmSettings,
        sh: &ShootSettings,
    ) -> Result<GpuVpls> {
        let blocks = s.resolution.div_ceil(sh.stride);
        let slots = maps.view_count * blocks * blocks;
        let params = upload::uniform(
            ctx,
            "rsm_vpl_params",
            &RsmVplParams {
                size: s.resolution,
                stride: sh.stride,
                blocks,
                view_count: maps.view_count,
            },
        );
        let [position, normal, flux] = ["rsm_vpl_position", "rsm_vpl_normal", "rsm_vpl_flux"]
            .map(|l| color_buffer(ctx, l, slots as usize));
        self.vpls
            .bind()
            .buffer("params", &params)
            .buffer("rsm_position", &maps.position)
            .buffer("rsm_normal", &maps.normal)
            .buffer("rsm_flux", &maps.flux)
            .buffer("vpl_position", &position)
            .buffer("vpl_normal", &normal)
            .buffer("vpl_flux", &flux)
            .record(
                ctx,
                &mut sub.encoder,
                Dispatch::Pixels(blocks, blocks),
                None,
            )?;
        Ok(GpuVpls {
            texels: GpuTexels {
                position,
                normal,
                flux,
                header: super::header(ctx, &[]),
                view_count: 0,
                maps: None,
            },
            slots,
        })
    }

    /// The VPLs of maps on the GPU, selected there and read back without the slots that
    /// reflect nothing: the reference's `select_vpls` list (the parity tests').
    pub fn select_vpls(
        &self,
        ctx: &GpuContext,
        maps: &GpuTexels,
        s: &RsmSettings,
        sh: &ShootSettings,
    ) -> Result<Vec<RsmTexel>> {
        let mut sub = Submission::new(ctx, "rsm_select_vpls", None);
        let vpls = self.record_select_vpls(ctx, &mut sub, maps, s, sh)?;
        sub.finish()?;
        let slots = vpls.slots as usize;
        let read = |b: &wgpu::Buffer| -> Result<Vec<Vec3>> {
            let v: Vec<[f32; 4]> = read_buffer(ctx, b, slots)?;
            Ok(v.iter().map(|x| Vec3::new(x[0], x[1], x[2])).collect())
        };
        let t = &vpls.texels;
        let (position, normal, flux) = (read(&t.position)?, read(&t.normal)?, read(&t.flux)?);
        Ok((0..slots)
            .filter(|&k| flux[k] != Vec3::ZERO)
            .map(|k| RsmTexel {
                position: position[k],
                normal: normal[k],
                flux: flux[k],
            })
            .collect())
    }

    /// Record the shooting of `vpls`: their splat rectangles, the tiles' boxes, the tile
    /// masks and the splats (twins of `rsm::shoot::splat_rects`, `tile_masks` and
    /// `shoot_occluded`; the boxes cull tiles for the 3D volume; `occlusion_steps` 0: no
    /// occlusion test).
    #[allow(clippy::too_many_arguments)]
    pub fn record_shoot(
        &self,
        ctx: &GpuContext,
        sub: &mut Submission,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        vpls: &GpuVpls,
        sh: &ShootSettings,
        occlusion_steps: u32,
    ) -> Result<ShootBuffers> {
        let (tw, th) = (gb.width.div_ceil(TILE), gb.height.div_ceil(TILE));
        let words = mask_words(vpls.slots as usize);
        let inv = cam.inv_view.to_cols_array_2d();
        let r = sh.radius();
        let block = RsmShootParams {
            inv_view_x: inv[0],
            inv_view_y: inv[1],
            inv_view_z: inv[2],
            inv_view_w: inv[3],
            image: [0.0, 0.0, gb.width as f32, gb.height as f32],
            view_proj: cam.view_proj.to_cols_array_2d(),
            // No cut-off (r = ∞): 0, the whole image, and no volume.
            splat: [
                if r.is_finite() { r } else { 0.0 },
                (sh.volume && r.is_finite()) as u32 as f32,
                occlusion_steps as f32,
                0.0,
            ],
            counts: [vpls.slots, words, tw, th],
        };
        let params = upload::uniform(ctx, "rsm_shoot_params", &block);
        let rects = color_buffer(ctx, "rsm_splat_rects", vpls.slots as usize);
        let masks = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("rsm_tile_masks"),
            size: (tw * th * words).max(1) as u64 * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let boxes = color_buffer(ctx, "rsm_tile_boxes", 2 * (tw * th) as usize);
        let radiance = color_buffer(ctx, "rsm_indirect", gb.pixel_count());
        let t = &vpls.texels;
        let mut steps = vec![(&self.rects, Dispatch::Pixels(64, vpls.slots.div_ceil(64)))];
        if block.splat[1] != 0.0 {
            // The tiles' boxes, for the volume's culling only.
            steps.push((&self.bounds, Dispatch::Pixels(tw, th)));
        }
        steps.push((&self.masks, Dispatch::Pixels(words, tw * th)));
        for (pass, size) in steps {
            // Each entry point binds what it uses.
            pass.bind()
                .buffer("params", &params)
                .gbuffer(gb)
                .buffer("rsm_position", &t.position)
                .buffer("rsm_normal", &t.normal)
                .buffer("rsm_flux", &t.flux)
                .buffer("rects", &rects)
                .buffer("tile_mask", &masks)
                .buffer("tile_box", &boxes)
                .buffer("radiance", &radiance)
                .record(ctx, &mut sub.encoder, size, None)?;
        }
        // The splats, a dispatch per chunk of VPLs, each adding to the sums the one before
        // it left (shaders/common/vpl_chunk.wgsl).
        let chunks = VplChunks::record(ctx, &mut sub.encoder, t, Some(&rects), vpls.slots);
        for c in 0..chunks.count {
            let bindings = self
                .shoot
                .bind()
                .buffer("params", &params)
                .gbuffer(gb)
                .buffer("tile_mask", &masks)
                .buffer("radiance", &radiance);
            let size = Dispatch::Pixels(gb.width, gb.height);
            chunks
                .bind(bindings, c)
                .record(ctx, &mut sub.encoder, size, None)?;
        }
        Ok(ShootBuffers {
            radiance,
            rects,
            masks,
        })
    }

    /// VPL shooting of `vpls` given on the CPU (the reference's, or
    /// [`RsmPass::select_vpls`]'s) in one submission: the image and the wall time, ms.
    pub fn shoot(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        vpls: &[RsmTexel],
        sh: &ShootSettings,
    ) -> Result<(ColorImage, f64)> {
        let uploaded = GpuVpls {
            texels: GpuTexels::upload(ctx, vpls, &[]),
            slots: vpls.len() as u32,
        };
        let mut sub = Submission::new(ctx, "rsm_shoot", None);
        let out = self.record_shoot(ctx, &mut sub, gb, cam, &uploaded, sh, 0)?;
        let ms = sub.finish()?;
        Ok((read_color(ctx, gb, &out.radiance)?, ms))
    }

    /// The rectangles and tile masks the GPU makes for `vpls` (given on the CPU), read
    /// back: what the parity tests hold to `rsm::shoot::splat_rects` and `tile_masks`.
    pub fn splat_lists(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        vpls: &[RsmTexel],
        sh: &ShootSettings,
    ) -> Result<(Vec<[u32; 4]>, Vec<u32>)> {
        let uploaded = GpuVpls {
            texels: GpuTexels::upload(ctx, vpls, &[]),
            slots: vpls.len() as u32,
        };
        let mut sub = Submission::new(ctx, "rsm_splat_lists", None);
        let out = self.record_shoot(ctx, &mut sub, gb, cam, &uploaded, sh, 0)?;
        sub.finish()?;
        let rects: Vec<[f32; 4]> = read_buffer(ctx, &out.rects, vpls.len())?;
        let (tw, th) = (gb.width.div_ceil(TILE), gb.height.div_ceil(TILE));
        let words = mask_words(vpls.len());
        let masks: Vec<u32> = read_buffer(ctx, &out.masks, (tw * th * words) as usize)?;
        Ok((rects.iter().map(|r| r.map(|v| v as u32)).collect(), masks))
    }
}
