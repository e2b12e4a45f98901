//! Compute passes over the image and their outputs: a compiled pass with its bindings given
//! by their WGSL names ([`ComputePass`], [`Bindings`]), and the one-`vec4`-per-pixel colour buffers the
//! light passes write ([`color_buffer`], [`read_color`]).

use ssgi_reference::image::ColorImage;

use crate::context::GpuContext;
use crate::error::{GpuError, Result};
use crate::gpu_gbuffer::GpuGBuffer;
use crate::readback::read_buffer;
use crate::submission::Submission;
use crate::timing::GpuTimer;

/// Which image a technique's GPU run returns: its raw pass alone (what the level-1 parity
/// tests compare before the blur), or the final image, blurred when its settings ask for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Raw,
    Final,
}

/// How a technique's GPU run is made: which image it returns, and how its passes are timed.
#[derive(Clone, Copy)]
pub struct Run<'a> {
    pub stage: Stage,
    /// GPU timestamps where the adapter has them; `None`: wall time from submission to idle.
    pub timer: Option<&'a GpuTimer>,
}

impl Run<'static> {
    /// The raw pass alone, wall-clock timed.
    pub const RAW: Run<'static> = Run {
        stage: Stage::Raw,
        timer: None,
    };
    /// The final image, wall-clock timed.
    pub const FINAL: Run<'static> = Run {
        stage: Stage::Final,
        timer: None,
    };
}

impl<'a> Run<'a> {
    /// The same run timed by `timer`.
    pub fn timed(self, timer: Option<&'a GpuTimer>) -> Run<'a> {
        Run {
            stage: self.stage,
            timer,
        }
    }
}

/// A compiled compute pass over the image in 8×8 workgroups. Its bindings are given by their
/// WGSL names through [`ComputePass::bind`], checked against the names naga reads from the
/// shader before anything is dispatched.
pub struct ComputePass {
    pipeline: wgpu::ComputePipeline,
    label: &'static str,
    /// The `@group(0)` bindings its entry point uses: (WGSL name, `@binding` index), by index.
    slots: Vec<(String, u32)>,
    /// Every `@group(0)` binding the module declares (other entry points may use more).
    declared: Vec<String>,
}

/// A resource bound to one of a pass's bindings.
enum Resource<'a> {
    Buffer(&'a wgpu::Buffer),
    /// `size` bytes of a buffer from `offset` (a multiple of the adapter's uniform or storage
    /// offset alignment).
    Range(&'a wgpu::Buffer, u64, u64),
    Texture(&'a wgpu::Texture),
}

/// The bindings of one dispatch, given by name:
///
/// ```ignore
/// pass.bind()
///     .buffer("params", &params)
///     .gbuffer(gb)                 // gbuffer_position, gbuffer_normal, gbuffer_albedo
///     .buffer("kernel", &kernel)
///     .buffer("ao", &out)
///     .dispatch(ctx, gb.width, gb.height, timer)?;
/// ```
#[must_use = "bindings do nothing until dispatched"]
pub struct Bindings<'a> {
    pass: &'a ComputePass,
    given: Vec<(&'a str, Resource<'a>)>,
}

impl ComputePass {
    /// The pass of the module's entry point `main`.
    pub fn new(ctx: &GpuContext, label: &'static str, source: String) -> Result<ComputePass> {
        Self::entry(ctx, label, source, "main")
    }

    /// The pass of the module's entry point `entry` (a module with one entry point per mode
    /// compiles one pass per entry point).
    pub fn entry(
        ctx: &GpuContext,
        label: &'static str,
        source: String,
        entry: &'static str,
    ) -> Result<ComputePass> {
        let Reflected { slots, declared } = binding_names(label, &source, entry)?;
        let pipeline = ctx.scoped(label, || {
            let module = ctx
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(label),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
            ctx.device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(label),
                    layout: None,
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                })
        })?;
        Ok(ComputePass {
            pipeline,
            label,
            slots,
            declared,
        })
    }

    /// The shader's binding names, in `@binding` order.
    pub fn binding_names(&self) -> impl Iterator<Item = &str> {
        self.slots.iter().map(|(n, _)| n.as_str())
    }

    /// Start giving this pass's bindings by name.
    pub fn bind(&self) -> Bindings<'_> {
        Bindings {
            pass: self,
            given: Vec::new(),
        }
    }

    /// The binding index of every given resource the entry point uses, checked: each name is
    /// one the module declares (a name it declares but this entry point does not use is
    /// passed over), given once, and every binding the entry point uses is given.
    fn resolve<'r>(
        &self,
        given: &'r [(&str, Resource<'r>)],
    ) -> Result<Vec<(u32, &'r Resource<'r>)>> {
        let fail = |message: String| GpuError::Binding {
            pass: self.label.to_string(),
            message,
        };
        let mut out = Vec::with_capacity(given.len());
        for (k, (name, resource)) in given.iter().enumerate() {
            if !self.declared.iter().any(|d| d == name) {
                let known = self.declared.join(", ");
                return Err(fail(format!(
                    "the shader has no binding `{name}` (it has: {known})"
                )));
            }
            if given[..k].iter().any(|(n, _)| n == name) {
                return Err(fail(format!("`{name}` given twice")));
            }
            if let Some((_, index)) = self.slots.iter().find(|(n, _)| n == name) {
                out.push((*index, resource));
            }
        }
        if let Some((name, index)) = self
            .slots
            .iter()
            .find(|(n, _)| !given.iter().any(|(g, _)| g == n))
        {
            return Err(fail(format!(
                "binding `{name}` (@binding({index})) not given"
            )));
        }
        Ok(out)
    }
}

/// What naga reads of a pass's bindings.
struct Reflected {
    /// The bindings the entry point uses: (name, `@binding`), by index.
    slots: Vec<(String, u32)>,
    /// Every binding the module declares.
    declared: Vec<String>,
}

/// The `@group(0)` bindings that `entry` uses (name, index; by index) and every one the module
/// declares, read by naga (its validator knows which globals each entry point reaches, as
/// wgpu's derived bind group layout does).
fn binding_names(label: &str, source: &str, entry: &str) -> Result<Reflected> {
    let fail = |message: String| GpuError::Validation {
        pass: label.to_string(),
        message,
    };
    let (module, info) = crate::shaders::reflect(source).map_err(fail)?;
    let index = module
        .entry_points
        .iter()
        .position(|e| e.name == entry)
        .ok_or_else(|| fail(format!("no entry point `{entry}`")))?;
    let uses = info.get_entry_point(index);
    let mut slots = Vec::new();
    let mut declared = Vec::new();
    for (handle, var) in module.global_variables.iter() {
        let Some(b) = var.binding.as_ref().filter(|b| b.group == 0) else {
            continue;
        };
        let name = var.name.clone().unwrap_or_default();
        if !uses[handle].is_empty() {
            slots.push((name.clone(), b.binding));
        }
        declared.push(name);
    }
    slots.sort_by_key(|(_, b)| *b);
    Ok(Reflected { slots, declared })
}

impl<'a> Bindings<'a> {
    /// Bind a buffer (uniform or storage) to the binding named `name`.
    pub fn buffer(mut self, name: &'a str, buffer: &'a wgpu::Buffer) -> Self {
        self.given.push((name, Resource::Buffer(buffer)));
        self
    }

    /// Bind `size` bytes of `buffer` from `offset` to the binding named `name`.
    pub fn buffer_range(
        mut self,
        name: &'a str,
        buffer: &'a wgpu::Buffer,
        offset: u64,
        size: u64,
    ) -> Self {
        self.given
            .push((name, Resource::Range(buffer, offset, size)));
        self
    }

    /// Several buffers at once, by name.
    pub fn buffers<const N: usize>(mut self, buffers: [(&'a str, &'a wgpu::Buffer); N]) -> Self {
        for (name, buffer) in buffers {
            self = self.buffer(name, buffer);
        }
        self
    }

    /// Bind a texture to the binding named `name`.
    pub fn texture(mut self, name: &'a str, texture: &'a wgpu::Texture) -> Self {
        self.given.push((name, Resource::Texture(texture)));
        self
    }

    /// [`Bindings::texture`] where there is a texture (a shader that reads `name` with none
    /// given is refused when dispatched, naming it).
    pub fn texture_if(self, name: &'a str, texture: Option<&'a wgpu::Texture>) -> Self {
        match texture {
            Some(t) => self.texture(name, t),
            None => self,
        }
    }

    /// Bind the G-buffer's textures that the shader declares, by the pass interface's names
    /// (`gbuffer_position`, `gbuffer_normal`, `gbuffer_albedo`; `docs/pass-interface.md`).
    pub fn gbuffer(mut self, gb: &'a GpuGBuffer) -> Self {
        for (name, texture) in [
            ("gbuffer_position", &gb.position),
            ("gbuffer_normal", &gb.normal),
            ("gbuffer_albedo", &gb.albedo),
        ] {
            if self.pass.declared.iter().any(|n| n == name) {
                self = self.texture(name, texture);
            }
        }
        self
    }

    /// Run over `width × height` pixels; returns the pass time in ms: from `timer`'s
    /// timestamps when given, else the wall time from submission to idle.
    pub fn dispatch(
        self,
        ctx: &GpuContext,
        width: u32,
        height: u32,
        timer: Option<&GpuTimer>,
    ) -> Result<f64> {
        let mut sub = Submission::new(ctx, self.pass.label, timer);
        self.record(ctx, &mut sub.encoder, Dispatch::Pixels(width, height), None)?;
        sub.finish()
    }

    /// Record the pass into `encoder` (submitted by the caller, with the other passes of the
    /// same technique), over `size`, writing `timestamps` where given.
    pub fn record(
        self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        size: Dispatch,
        timestamps: Option<wgpu::ComputePassTimestampWrites>,
    ) -> Result<()> {
        let pass = self.pass;
        let resolved = pass.resolve(&self.given)?;
        ctx.scoped(pass.label, || {
            let views: Vec<Option<wgpu::TextureView>> = resolved
                .iter()
                .map(|(_, r)| match r {
                    Resource::Texture(t) => Some(t.create_view(&Default::default())),
                    Resource::Buffer(_) | Resource::Range(..) => None,
                })
                .collect();
            let entries: Vec<wgpu::BindGroupEntry> = resolved
                .iter()
                .zip(&views)
                .map(|((index, r), view)| wgpu::BindGroupEntry {
                    binding: *index,
                    resource: match (r, view) {
                        (Resource::Buffer(buf), _) => buf.as_entire_binding(),
                        (Resource::Range(buf, offset, size), _) => {
                            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                                buffer: buf,
                                offset: *offset,
                                size: wgpu::BufferSize::new(*size),
                            })
                        }
                        (Resource::Texture(_), Some(v)) => wgpu::BindingResource::TextureView(v),
                        (Resource::Texture(_), None) => unreachable!("texture bindings have views"),
                    },
                })
                .collect();
            let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(pass.label),
                layout: &pass.pipeline.get_bind_group_layout(0),
                entries: &entries,
            });
            let mut compute = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(pass.label),
                timestamp_writes: timestamps,
            });
            compute.set_pipeline(&pass.pipeline);
            compute.set_bind_group(0, &bind_group, &[]);
            match size {
                Dispatch::Pixels(width, height) => {
                    compute.dispatch_workgroups(width.div_ceil(8), height.div_ceil(8), 1)
                }
                Dispatch::Indirect(args) => compute.dispatch_workgroups_indirect(args, 0),
            }
        })
    }
}

/// How many workgroups a recorded pass runs.
pub enum Dispatch<'a> {
    /// 8×8 workgroups over this many pixels (width, height).
    Pixels(u32, u32),
    /// The workgroup counts (x, y, z: three u32) an earlier pass wrote into this buffer.
    Indirect(&'a wgpu::Buffer),
}

/// A storage buffer of one `vec4<f32>` per pixel.
pub fn color_buffer(ctx: &GpuContext, label: &str, pixels: usize) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (pixels.max(1) * 16) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// Read a colour buffer back as the reference's image type.
pub fn read_color(ctx: &GpuContext, gb: &GpuGBuffer, buffer: &wgpu::Buffer) -> Result<ColorImage> {
    let values: Vec<[f32; 4]> = read_buffer(ctx, buffer, gb.pixel_count())?;
    Ok(ColorImage {
        width: gb.width,
        height: gb.height,
        value: values
            .iter()
            .map(|v| glam::Vec3::new(v[0], v[1], v[2]))
            .collect(),
        coverage: gb.coverage.clone(),
    })
}
