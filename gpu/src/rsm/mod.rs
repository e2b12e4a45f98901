//! Reflective shadow maps on the GPU: twin of `ssgi_reference::rsm::generate`. Each light
//! view is a render pass with the reference's matrices writing world position, normal and
//! flux (f32 bits in Rgba32Uint targets) over a Depth32Float buffer; read back into the
//! reference's [`RsmView`] type.

pub mod multires;

use glam::Vec3;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::image::ColorImage;
use ssgi_reference::params::{InterfaceCamera, RsmLowresParams, RsmShootParams, RsmVplParams};
use ssgi_reference::rsm::lowres::LowResSettings;
use ssgi_reference::rsm::shoot::{ShootSettings, splat_rects, tile_lists};
use ssgi_reference::rsm::{RsmSettings, RsmTexel, RsmView, view_params};
use ssgi_reference::scene::{Light, Mesh};
use ssgi_reference::shadow::light_views;

use crate::compute::{ComputePass, color_buffer, read_color};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gbuffer::GpuMesh;
use crate::gpu_gbuffer::GpuGBuffer;
use crate::interface::{self, ParamBlock};
use crate::raster_pipeline::{DEPTH_FORMAT, encode_draw, triangle_pipeline};
use crate::readback::{read_buffer, read_texture_u32};
use crate::{shaders, upload};

const TARGET: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// How [`RsmPass::indirect`] evaluates the maps.
#[derive(Clone, Copy, Debug)]
pub enum RsmIndirect {
    /// Every texel of every view a pixel light.
    Exhaustive,
    /// The gathering pattern at every pixel.
    Gather,
    /// The gathering pattern on a low-resolution grid, interpolated (`rsm::lowres`).
    Interpolated(LowResSettings),
    /// VPLs splatted within their cut-off rectangles (`rsm::shoot`).
    Shoot(ShootSettings),
}

/// RSM texels (or VPLs) in storage buffers — position, normal and flux, a vec4 each, the views
/// one after another — and the maps' side and light matrices (the pass interface's `rsm`
/// header): what the gathering pass reads.
pub struct GpuTexels {
    pub position: wgpu::Buffer,
    pub normal: wgpu::Buffer,
    pub flux: wgpu::Buffer,
    /// The interface's `rsm` input: (side, views), then the views' light matrices.
    pub header: wgpu::Buffer,
    pub view_count: u32,
}

impl GpuTexels {
    /// Upload texels computed elsewhere (the CPU's maps, or selected VPLs).
    pub fn upload(ctx: &GpuContext, texels: &[RsmTexel], views: &[CameraMatrices]) -> GpuTexels {
        // (upload::storage pads empty slices: a scene without lights has no views.)
        let [position, normal, flux] = interface::rsm_texel_words(texels);
        GpuTexels {
            position: upload::storage(ctx, "rsm_texel_position", &position),
            normal: upload::storage(ctx, "rsm_texel_normal", &normal),
            flux: upload::storage(ctx, "rsm_texel_flux", &flux),
            header: header(ctx, views),
            view_count: views.len() as u32,
        }
    }

    /// The CPU's (or read-back) maps.
    pub fn from_views(ctx: &GpuContext, views: &[RsmView]) -> GpuTexels {
        let texels: Vec<RsmTexel> = views
            .iter()
            .flat_map(|v| v.texels.iter().copied())
            .collect();
        let cams: Vec<CameraMatrices> = views.iter().map(|v| v.view).collect();
        GpuTexels::upload(ctx, &texels, &cams)
    }
}

/// The interface's `rsm` input for maps seen through `views` (all of one side).
fn header(ctx: &GpuContext, views: &[CameraMatrices]) -> wgpu::Buffer {
    let side = views.first().map_or(0, |v| v.width);
    upload::storage(ctx, "rsm_header", &interface::rsm_header_words(side, views))
}

/// The gather's parameter block (rsm/gather.toml) at settings `s`.
pub fn gather_params(s: &RsmSettings) -> ParamBlock {
    ParamBlock::builtin(shaders::RSM_GATHER_TOML, "gather.toml", |name| {
        Some(match name {
            "radius" => s.radius as f64,
            "resolution" => s.resolution as f64,
            "samples" => s.samples as f64,
            _ => return None,
        })
    })
}

/// The entry points of `rsm/gather.wgsl`, one pipeline each.
struct GatherPasses {
    exhaustive: ComputePass,
    gather: ComputePass,
    grid_samples: ComputePass,
    interpolate: ComputePass,
}

/// The compiled RSM pipelines: generation, gathering and shooting.
pub struct RsmPass {
    pipeline: wgpu::RenderPipeline,
    gather: GatherPasses,
    shoot: ComputePass,
    vpls: ComputePass,
}

impl RsmPass {
    pub fn new(ctx: &GpuContext) -> Result<RsmPass> {
        ctx.require_render_target(TARGET)?;
        let pipeline = triangle_pipeline(
            ctx,
            "rsm_pipeline",
            shaders::rsm(),
            "fs_main",
            &[],
            &wgpu::vertex_attr_array![0 => Float32x3],
            &[TARGET; 3],
        )?;
        Ok(RsmPass {
            pipeline,
            gather: GatherPasses {
                exhaustive: ComputePass::entry(
                    ctx,
                    "rsm_exhaustive",
                    shaders::rsm_gather(),
                    "exhaustive",
                )?,
                gather: ComputePass::entry(ctx, "rsm_gather", shaders::rsm_gather(), "main")?,
                grid_samples: ComputePass::entry(
                    ctx,
                    "rsm_grid_samples",
                    shaders::rsm_gather(),
                    "grid_samples",
                )?,
                interpolate: ComputePass::entry(
                    ctx,
                    "rsm_interpolate",
                    shaders::rsm_gather(),
                    "interpolate",
                )?,
            },
            shoot: ComputePass::new(ctx, "rsm_shoot", shaders::rsm_shoot())?,
            vpls: ComputePass::new(ctx, "rsm_vpls", shaders::rsm_vpls())?,
        })
    }

    /// Render every light's RSM views and read them back.
    pub fn generate(
        &self,
        ctx: &GpuContext,
        mesh: &Mesh,
        gpu_mesh: &GpuMesh,
        lights: &[Light],
        s: &RsmSettings,
    ) -> Result<Vec<RsmView>> {
        let bounds = mesh.bounds();
        let mut out = Vec::new();
        for light in lights {
            for view in light_views(light, bounds, s.resolution) {
                let targets = self.draw(ctx, gpu_mesh, light, &view)?;
                let read = |k: usize| -> Result<Vec<f32>> {
                    Ok(read_texture_u32(ctx, &targets[k])?
                        .into_iter()
                        .map(f32::from_bits)
                        .collect())
                };
                let (p, n, f) = (read(0)?, read(1)?, read(2)?);
                let v3 = |v: &[f32], i: usize| Vec3::new(v[4 * i], v[4 * i + 1], v[4 * i + 2]);
                let texels = (0..(s.resolution * s.resolution) as usize)
                    .map(|i| RsmTexel {
                        position: v3(&p, i),
                        normal: v3(&n, i),
                        flux: v3(&f, i),
                    })
                    .collect();
                out.push(RsmView { view, texels });
            }
        }
        Ok(out)
    }

    /// Render every light's RSM views into storage buffers that stay on the GPU (each target
    /// copied in place, no readback), for [`RsmPass::gather_from`]. Rows of a copy must be
    /// 256-byte aligned, so a resolution that is not a multiple of 16 is read back and
    /// uploaded instead (same bits).
    pub fn generate_resident(
        &self,
        ctx: &GpuContext,
        mesh: &Mesh,
        gpu_mesh: &GpuMesh,
        lights: &[Light],
        s: &RsmSettings,
    ) -> Result<GpuTexels> {
        let n = s.resolution;
        let row = n * 16;
        if !row.is_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) {
            let views = self.generate(ctx, mesh, gpu_mesh, lights, s)?;
            return Ok(GpuTexels::from_views(ctx, &views));
        }
        let bounds = mesh.bounds();
        let views: Vec<(&Light, CameraMatrices)> = lights
            .iter()
            .flat_map(|l| light_views(l, bounds, n).into_iter().map(move |v| (l, v)))
            .collect();
        let cams: Vec<CameraMatrices> = views.iter().map(|(_, v)| *v).collect();
        let map_bytes = n as u64 * n as u64 * 16;
        let buffer = |label: &str| {
            ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: views.len().max(1) as u64 * map_bytes,
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_DST
                    | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let maps = GpuTexels {
            position: buffer("rsm_resident_position"),
            normal: buffer("rsm_resident_normal"),
            flux: buffer("rsm_resident_flux"),
            header: header(ctx, &cams),
            view_count: cams.len() as u32,
        };
        for (k, (light, cam)) in views.iter().enumerate() {
            let targets = self.draw(ctx, gpu_mesh, light, cam)?;
            let mut encoder = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("rsm_resident_copy"),
                });
            for (target, dst) in targets
                .iter()
                .zip([&maps.position, &maps.normal, &maps.flux])
            {
                encoder.copy_texture_to_buffer(
                    wgpu::TexelCopyTextureInfo {
                        texture: target,
                        mip_level: 0,
                        origin: wgpu::Origin3d::ZERO,
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::TexelCopyBufferInfo {
                        buffer: dst,
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: k as u64 * map_bytes,
                            bytes_per_row: Some(row),
                            rows_per_image: Some(n),
                        },
                    },
                    wgpu::Extent3d {
                        width: n,
                        height: n,
                        depth_or_array_layers: 1,
                    },
                );
            }
            ctx.queue.submit([encoder.finish()]);
        }
        ctx.wait()?;
        Ok(maps)
    }

    /// Indirect radiance at the camera's pixels from `views` computed elsewhere (twins of
    /// `rsm::exhaustive`, `rsm::gather`, `rsm::lowres::gather_interpolated` and
    /// `rsm::shoot::shoot`): the views uploaded, then [`RsmPass::indirect_from`]. Returns the
    /// image and the passes' time, ms (wall time).
    pub fn indirect(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        views: &[RsmView],
        s: &RsmSettings,
        how: &RsmIndirect,
    ) -> Result<(ColorImage, f64)> {
        self.indirect_from(ctx, gb, cam, &GpuTexels::from_views(ctx, views), s, how)
    }

    /// The low-resolution gather's block for this image.
    fn lowres(gb: &GpuGBuffer, how: &RsmIndirect) -> RsmLowresParams {
        let (factor, (grid_width, grid_height), thresholds) = match how {
            RsmIndirect::Interpolated(l) => (
                l.factor,
                l.grid(gb.width, gb.height),
                [l.position_threshold, l.normal_threshold, 0.0, 0.0],
            ),
            _ => (1, (1, 1), [0.0; 4]),
        };
        RsmLowresParams {
            factor,
            grid_width,
            grid_height,
            pad0: 0,
            thresholds,
        }
    }

    /// Indirect radiance from maps already on the GPU (uploaded, or rendered by
    /// [`RsmPass::generate_resident`]); shooting selects its VPLs from them on the GPU
    /// ([`RsmPass::select_vpls`]).
    pub fn indirect_from(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        maps: &GpuTexels,
        s: &RsmSettings,
        how: &RsmIndirect,
    ) -> Result<(ColorImage, f64)> {
        // The gather is an interface shader (rsm/gather.wgsl): the interface's camera, the
        // G-buffer, its parameter block and pattern, the maps as its `rsm` inputs, `output`.
        let block = gather_params(s);
        let patterns = block
            .pattern_data()
            .expect("gather.toml's pattern is known");
        let pattern = upload::storage(ctx, "rsm_pattern", &patterns[0].1);
        let out = color_buffer(ctx, "rsm_indirect", gb.pixel_count());
        let camera = upload::uniform(ctx, "rsm_camera", &InterfaceCamera::new(cam));
        let params = upload::bytes(ctx, "rsm_gather_params", &block.bytes());
        let lowres = upload::uniform(ctx, "rsm_lowres_params", &Self::lowres(gb, how));
        let grid = match how {
            RsmIndirect::Interpolated(l) => {
                let (gw, gh) = l.grid(gb.width, gb.height);
                color_buffer(ctx, "rsm_grid", (gw * gh) as usize)
            }
            _ => color_buffer(ctx, "rsm_grid", 1),
        };
        // Every entry point binds what it uses of these; the grid is written by
        // `grid_samples` and read by `interpolate`.
        let run = |pass: &ComputePass, (w, h)| {
            pass.bind()
                .buffer("camera", &camera)
                .buffer("params", &params)
                .gbuffer(gb)
                .buffer("rsm", &maps.header)
                .buffer("rsm_position", &maps.position)
                .buffer("rsm_normal", &maps.normal)
                .buffer("rsm_flux", &maps.flux)
                .buffer("pattern", &pattern)
                .buffer("output", &out)
                .buffer("lowres", &lowres)
                .buffer("grid", &grid)
                .dispatch(ctx, w, h, None)
        };
        let image = (gb.width, gb.height);
        let passes = &self.gather;
        let ms = match how {
            RsmIndirect::Exhaustive => run(&passes.exhaustive, image)?,
            RsmIndirect::Gather => run(&passes.gather, image)?,
            RsmIndirect::Interpolated(l) => {
                let (gw, gh) = l.grid(gb.width, gb.height);
                run(&passes.grid_samples, (gw, gh))? + run(&passes.interpolate, image)?
            }
            RsmIndirect::Shoot(sh) => {
                let start = std::time::Instant::now();
                let vpls = self.select_vpls(ctx, maps, s, sh)?;
                let select_ms = start.elapsed().as_secs_f64() * 1e3;
                let (image, ms) = self.shoot(ctx, gb, cam, &vpls, sh)?;
                return Ok((image, select_ms + ms));
            }
        };
        Ok((read_color(ctx, gb, &out)?, ms))
    }

    /// The VPLs of maps on the GPU (twin of `rsm::shoot::select_vpls`): selected by a compute
    /// pass, read back (a few kilobytes, not the maps) and those that reflect nothing
    /// dropped, as the reference does. The CPU then computes their splat rectangles, so both
    /// backends splat the same VPLs into the same rectangles.
    pub fn select_vpls(
        &self,
        ctx: &GpuContext,
        maps: &GpuTexels,
        s: &RsmSettings,
        sh: &ShootSettings,
    ) -> Result<Vec<RsmTexel>> {
        let blocks = s.resolution.div_ceil(sh.stride);
        let slots = (maps.view_count * blocks * blocks) as usize;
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
        let out: Vec<wgpu::Buffer> = ["rsm_vpl_position", "rsm_vpl_normal", "rsm_vpl_flux"]
            .iter()
            .map(|l| color_buffer(ctx, l, slots))
            .collect();
        self.vpls
            .bind()
            .buffer("params", &params)
            .buffer("rsm_position", &maps.position)
            .buffer("rsm_normal", &maps.normal)
            .buffer("rsm_flux", &maps.flux)
            .buffer("vpl_position", &out[0])
            .buffer("vpl_normal", &out[1])
            .buffer("vpl_flux", &out[2])
            .dispatch(ctx, blocks, blocks, None)?;
        let read = |b: &wgpu::Buffer| -> Result<Vec<Vec3>> {
            let v: Vec<[f32; 4]> = read_buffer(ctx, b, slots)?;
            Ok(v.iter().map(|x| Vec3::new(x[0], x[1], x[2])).collect())
        };
        let (position, normal, flux) = (read(&out[0])?, read(&out[1])?, read(&out[2])?);
        Ok((0..slots)
            .filter(|&k| flux[k] != Vec3::ZERO)
            .map(|k| RsmTexel {
                position: position[k],
                normal: normal[k],
                flux: flux[k],
            })
            .collect())
    }

    /// VPL shooting of `vpls` (the reference's or [`RsmPass::select_vpls`]'s): their splat
    /// rectangles computed on the CPU, binned into tiles, splatted by the shooting pass.
    pub fn shoot(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        vpls: &[RsmTexel],
        sh: &ShootSettings,
    ) -> Result<(ColorImage, f64)> {
        let rects = splat_rects(vpls, cam, sh);
        let (ranges, entries) = tile_lists(&rects, gb.width, gb.height);
        let rects: Vec<[f32; 4]> = rects.iter().map(|r| r.map(|v| v as f32)).collect();
        let texels = GpuTexels::upload(ctx, vpls, &[]);
        let inv = cam.inv_view.to_cols_array_2d();
        let block = RsmShootParams {
            inv_view_x: inv[0],
            inv_view_y: inv[1],
            inv_view_z: inv[2],
            inv_view_w: inv[3],
            image: [0.0, 0.0, gb.width as f32, gb.height as f32],
        };
        let params = upload::uniform(ctx, "rsm_shoot_params", &block);
        let rects = upload::storage(ctx, "rsm_splat_rects", &rects);
        let ranges = upload::storage(ctx, "rsm_tile_ranges", &ranges);
        let entries = upload::storage(ctx, "rsm_tile_vpls", &entries);
        let out = color_buffer(ctx, "rsm_indirect", gb.pixel_count());
        let ms = self
            .shoot
            .bind()
            .buffer("params", &params)
            .gbuffer(gb)
            .buffer("rsm_position", &texels.position)
            .buffer("rsm_normal", &texels.normal)
            .buffer("rsm_flux", &texels.flux)
            .buffer("rects", &rects)
            .buffer("tile_ranges", &ranges)
            .buffer("tile_vpls", &entries)
            .buffer("radiance", &out)
            .dispatch(ctx, gb.width, gb.height, None)?;
        Ok((read_color(ctx, gb, &out)?, ms))
    }

    fn draw(
        &self,
        ctx: &GpuContext,
        mesh: &GpuMesh,
        light: &Light,
        view: &CameraMatrices,
    ) -> Result<Vec<wgpu::Texture>> {
        let size = wgpu::Extent3d {
            width: view.width,
            height: view.height,
            depth_or_array_layers: 1,
        };
        let targets = ctx.scoped("rsm_pass", || {
            let texture = |label: &str, format, extra| {
                ctx.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT | extra,
                    view_formats: &[],
                })
            };
            let targets: Vec<wgpu::Texture> = ["rsm_position", "rsm_normal", "rsm_flux"]
                .iter()
                .map(|l| texture(l, TARGET, wgpu::TextureUsages::COPY_SRC))
                .collect();
            let depth = texture("rsm_depth", DEPTH_FORMAT, wgpu::TextureUsages::empty());
            let views: Vec<wgpu::TextureView> = targets
                .iter()
                .map(|t| t.create_view(&Default::default()))
                .collect();
            let depth_view = depth.create_view(&Default::default());
            let params = upload::uniform(ctx, "rsm_params", &view_params(light, view));
            let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("rsm_bind_group"),
                layout: &self.pipeline.get_bind_group_layout(0),
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: params.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: mesh.triangles.as_entire_binding(),
                    },
                ],
            });
            let colours: Vec<(&wgpu::TextureView, f64)> = views.iter().map(|v| (v, 0.0)).collect();
            let mut encoder = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("rsm_encoder"),
                });
            encode_draw(
                &mut encoder,
                "rsm_pass",
                &self.pipeline,
                &bind_group,
                mesh,
                &colours,
                &depth_view,
                None,
            );
            ctx.queue.submit([encoder.finish()]);
            targets
        })?;
        ctx.wait()?;
        Ok(targets)
    }
}
