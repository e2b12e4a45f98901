//! The WGSL twin of `ssgi_reference::hash::pcg4d`, evaluated by a compute pass on a list of
//! inputs: the check that both sides produce the same bits.

use ssgi_reference::params::HashParams;

use crate::context::GpuContext;
use crate::error::Result;
use crate::readback::read_buffer;
use crate::{shaders, upload};

/// Evaluate pcg4d on the GPU for every input.
pub fn pcg4d_gpu(ctx: &GpuContext, inputs: &[[u32; 4]]) -> Result<Vec<[u32; 4]>> {
    const WORKGROUP: u32 = 64;
    let max =
        ctx.device.limits().max_compute_workgroups_per_dimension as usize * WORKGROUP as usize;
    ctx.require(
        &format!("room for {} hash inputs in one dispatch", inputs.len()),
        inputs.len() <= max,
    )?;
    ctx.scoped("hash", || -> Result<Vec<[u32; 4]>> {
        let module = ctx
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("hash_shader"),
                source: wgpu::ShaderSource::Wgsl(shaders::hash().into()),
            });
        let pipeline = ctx
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("hash_pipeline"),
                layout: None,
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            });
        let params = upload::uniform(
            ctx,
            "hash_params",
            &HashParams {
                count: inputs.len() as u32,
                pad0: 0,
                pad1: 0,
                pad2: 0,
            },
        );
        let input = upload::storage(ctx, "hash_inputs", inputs);
        let output = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("hash_outputs"),
            size: (inputs.len().max(1) * 16) as u64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("hash_bind_group"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: input.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: output.as_entire_binding(),
                },
            ],
        });
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("hash_encoder"),
            });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("hash_pass"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.dispatch_workgroups((inputs.len() as u32).div_ceil(WORKGROUP), 1, 1);
        }
        ctx.queue.submit([encoder.finish()]);
        read_buffer(ctx, &output, inputs.len())
    })?
}
