//! Reflective shadow maps on the GPU: twin of `ssgi_reference::rsm::generate`. Each light
//! view is a render pass with the reference's matrices writing world position, normal and
//! flux (f32 bits in Rgba32Uint targets) over a Depth32Float buffer; read back into the
//! reference's [`RsmView`] type.

use glam::Vec3;
use ssgi_reference::camera::CameraMatrices;
use ssgi_reference::params::RsmGatherParams;
use ssgi_reference::rsm::{RsmSettings, RsmTexel, RsmView, gather_pattern, view_params};
use ssgi_reference::rsm_lowres::LowResSettings;
use ssgi_reference::rsm_shoot::{ShootSettings, TILE, select_vpls, splat_rects, tile_lists};
use ssgi_reference::scene::{Light, Mesh};
use ssgi_reference::shadow::light_views;
use ssgi_reference::ssdo::ColorImage;

use crate::ao::{Binding, ComputePass, GpuGBuffer};
use crate::context::GpuContext;
use crate::error::Result;
use crate::gbuffer::GpuMesh;
use crate::raster_pipeline::{DEPTH_FORMAT, triangle_pipeline};
use crate::readback::read_texture_u32;
use crate::ssdo::{color_buffer, read_color};
use crate::{shaders, upload};

const TARGET: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

// The modes of `rsm_gather.wgsl` (same names there).
const MODE_EXHAUSTIVE: u32 = 0;
const MODE_GATHER: u32 = 1;
const MODE_GRID: u32 = 2;
const MODE_INTERPOLATE: u32 = 3;

/// How [`RsmPass::indirect`] evaluates the maps.
#[derive(Clone, Copy, Debug)]
pub enum RsmIndirect {
    /// Every texel of every view a pixel light.
    Exhaustive,
    /// The gathering pattern at every pixel.
    Gather,
    /// The gathering pattern on a low-resolution grid, interpolated (`rsm_lowres`).
    Interpolated(LowResSettings),
    /// VPLs splatted within their cut-off rectangles (`rsm_shoot`).
    Shoot(ShootSettings),
}

/// The compiled RSM pipelines: generation, gathering and shooting.
pub struct RsmPass {
    pipeline: wgpu::RenderPipeline,
    gather: ComputePass,
    shoot: ComputePass,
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
            gather: ComputePass::new(ctx, "rsm_gather", shaders::rsm_gather())?,
            shoot: ComputePass::new(ctx, "rsm_shoot", shaders::rsm_shoot())?,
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

    /// Indirect radiance at the camera's pixels from `views` (twins of `rsm::exhaustive`,
    /// `rsm::gather` and `rsm_lowres::gather_interpolated`). Returns the image and the
    /// passes' time, ms (wall time).
    pub fn indirect(
        &self,
        ctx: &GpuContext,
        gb: &GpuGBuffer,
        cam: &CameraMatrices,
        views: &[RsmView],
        s: &RsmSettings,
        how: &RsmIndirect,
    ) -> Result<(ColorImage, f64)> {
        let inv = cam.inv_view.to_cols_array_2d();
        let (factor, (grid_width, grid_height), thresholds) = match how {
            RsmIndirect::Interpolated(l) => (
                l.factor,
                l.grid(gb.width, gb.height),
                [l.position_threshold, l.normal_threshold, 0.0, 0.0],
            ),
            RsmIndirect::Shoot(_) => (1, (gb.width.div_ceil(TILE), 1), [0.0; 4]),
            _ => (1, (1, 1), [0.0; 4]),
        };
        // Shooting uploads the selected VPLs in place of the maps' texels, and their splat
        // rectangles (computed once, on the CPU, for both backends).
        let (vpls, rects): (Vec<RsmTexel>, Vec<[u32; 4]>) = match how {
            RsmIndirect::Shoot(sh) => {
                let vpls = select_vpls(views, sh);
                let rects = splat_rects(&vpls, cam, sh);
                (vpls, rects)
            }
            _ => (
                views
                    .iter()
                    .flat_map(|v| v.texels.iter().copied())
                    .collect(),
                Vec::new(),
            ),
        };
        let block = |mode: u32| RsmGatherParams {
            inv_view_x: inv[0],
            inv_view_y: inv[1],
            inv_view_z: inv[2],
            inv_view_w: inv[3],
            image: [0.0, 0.0, gb.width as f32, gb.height as f32],
            view_count: views.len() as u32,
            size: s.resolution,
            samples: match how {
                RsmIndirect::Shoot(_) => vpls.len() as u32,
                _ => s.samples,
            },
            mode,
            factor,
            grid_width,
            grid_height,
            pad: 0,
            thresholds,
        };
        let vec4 = |v: Vec3| v.extend(0.0).to_array();
        // (upload::storage pads empty slices: a scene without lights has no views.)
        let texels = |f: &dyn Fn(&RsmTexel) -> Vec3| -> Vec<[f32; 4]> {
            vpls.iter().map(|t| vec4(f(t))).collect()
        };
        let matrices: Vec<[f32; 16]> = views
            .iter()
            .map(|v| v.view.view_proj.to_cols_array())
            .collect();
        let pattern = gather_pattern(s);
        let position = upload::storage(ctx, "rsm_texel_position", &texels(&|t| t.position));
        let normal = upload::storage(ctx, "rsm_texel_normal", &texels(&|t| t.normal));
        let flux = upload::storage(ctx, "rsm_texel_flux", &texels(&|t| t.flux));
        let matrices = upload::storage(ctx, "rsm_view_proj", &matrices);
        let pattern = upload::storage(ctx, "rsm_pattern", &pattern);
        let out = color_buffer(ctx, "rsm_indirect", gb.pixel_count());
        let dispatch = |mode: u32, target: &wgpu::Buffer, grid: &wgpu::Buffer, w, h| {
            let params = upload::uniform(ctx, "rsm_gather_params", &block(mode));
            self.gather.run(
                ctx,
                &[
                    Binding::Buffer(&params),
                    Binding::Texture(&gb.position),
                    Binding::Texture(&gb.normal),
                    Binding::Texture(&gb.albedo),
                    Binding::Buffer(&position),
                    Binding::Buffer(&normal),
                    Binding::Buffer(&flux),
                    Binding::Buffer(&matrices),
                    Binding::Buffer(&pattern),
                    Binding::Buffer(target),
                    Binding::Buffer(grid),
                ],
                w,
                h,
                None,
            )
        };
        let ms = match how {
            RsmIndirect::Exhaustive | RsmIndirect::Gather => {
                let unused = color_buffer(ctx, "rsm_grid_unused", 1);
                let mode = if matches!(how, RsmIndirect::Exhaustive) {
                    MODE_EXHAUSTIVE
                } else {
                    MODE_GATHER
                };
                dispatch(mode, &out, &unused, gb.width, gb.height)?
            }
            RsmIndirect::Shoot(_) => {
                let (ranges, entries) = tile_lists(&rects, gb.width, gb.height);
                let rects: Vec<[f32; 4]> = rects.iter().map(|r| r.map(|v| v as f32)).collect();
                let params = upload::uniform(ctx, "rsm_shoot_params", &block(0));
                let rects = upload::storage(ctx, "rsm_splat_rects", &rects);
                let ranges = upload::storage(ctx, "rsm_tile_ranges", &ranges);
                let entries = upload::storage(ctx, "rsm_tile_vpls", &entries);
                self.shoot.run(
                    ctx,
                    &[
                        Binding::Buffer(&params),
                        Binding::Texture(&gb.position),
                        Binding::Texture(&gb.normal),
                        Binding::Texture(&gb.albedo),
                        Binding::Buffer(&position),
                        Binding::Buffer(&normal),
                        Binding::Buffer(&flux),
                        Binding::Buffer(&rects),
                        Binding::Buffer(&ranges),
                        Binding::Buffer(&entries),
                        Binding::Buffer(&out),
                    ],
                    gb.width,
                    gb.height,
                    None,
                )?
            }
            RsmIndirect::Interpolated(_) => {
                let grid = color_buffer(ctx, "rsm_grid", (grid_width * grid_height) as usize);
                let unused = color_buffer(ctx, "rsm_grid_unused", 1);
                dispatch(MODE_GRID, &grid, &unused, grid_width, grid_height)?
                    + dispatch(MODE_INTERPOLATE, &out, &grid, gb.width, gb.height)?
            }
        };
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
            let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = views
                .iter()
                .map(|v| {
                    Some(wgpu::RenderPassColorAttachment {
                        view: v,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                            store: wgpu::StoreOp::Store,
                        },
                    })
                })
                .collect();
            let mut encoder = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("rsm_encoder"),
                });
            {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("rsm_pass"),
                    color_attachments: &attachments,
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &depth_view,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Store,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&self.pipeline);
                pass.set_bind_group(0, &bind_group, &[]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.draw(0..mesh.vertex_count, 0..1);
            }
            ctx.queue.submit([encoder.finish()]);
            targets
        })?;
        ctx.wait()?;
        Ok(targets)
    }
}
