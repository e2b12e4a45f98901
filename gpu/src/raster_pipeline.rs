//! The one render-pipeline shape every rasterizing pass uses (G-buffer, its peel, shadow
//! maps, RSMs): the reference's triangle soup (32-byte vertices: position, normal, texture
//! coordinates), no culling, Depth32Float with LESS and depth writes — the CPU rasterizer's
//! rules — and colour targets written without blending.

use crate::context::GpuContext;
use crate::error::Result;

/// The depth format of every rasterizing pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A pipeline of `source`'s `vs_main` and `fragment_entry` (with override `constants`),
/// reading the vertex `attributes` and writing one unblended target per entry of `targets`.
pub fn triangle_pipeline(
    ctx: &GpuContext,
    label: &str,
    source: String,
    fragment_entry: &str,
    constants: &[(&str, f64)],
    attributes: &[wgpu::VertexAttribute],
    targets: &[wgpu::TextureFormat],
) -> Result<wgpu::RenderPipeline> {
    ctx.scoped(label, || {
        let module = ctx
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
        let targets: Vec<Option<wgpu::ColorTargetState>> = targets
            .iter()
            .map(|&format| {
                Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })
            })
            .collect();
        ctx.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: None,
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: 32,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(fragment_entry),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants,
                        ..Default::default()
                    },
                    targets: &targets,
                }),
                multiview_mask: None,
                cache: None,
            })
    })
}

/// Record one draw of `mesh` with `pipeline` and `bind_group` (at group 0): each colour target
/// cleared to its value in every channel, the depth buffer cleared to 1 (LESS keeps the
/// nearest), optionally timed.
#[allow(clippy::too_many_arguments)]
pub(crate) fn encode_draw(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    pipeline: &wgpu::RenderPipeline,
    bind_group: &wgpu::BindGroup,
    mesh: &crate::gbuffer::GpuMesh,
    colours: &[(&wgpu::TextureView, f64)],
    depth: &wgpu::TextureView,
    timestamps: Option<wgpu::RenderPassTimestampWrites>,
) {
    let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = colours
        .iter()
        .map(|(view, value)| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: *value,
                        g: *value,
                        b: *value,
                        a: *value,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })
        })
        .collect();
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &attachments,
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.set_vertex_buffer(0, mesh.vertices.slice(..));
    pass.draw(0..mesh.vertex_count, 0..1);
}
