//! The compiled GPU passes every technique's GPU run draws on, created once per context.

use anyhow::Result;
use ssgi_gpu::GpuContext;
use ssgi_gpu::ao::gtao::GtaoPass;
use ssgi_gpu::ao::hbao::HbaoPass;
use ssgi_gpu::ao::ssao::SsaoPass;
use ssgi_gpu::ao::vbao::VbaoPass;
use ssgi_gpu::gbuffer::GBufferPass;
use ssgi_gpu::rsm::RsmPass;
use ssgi_gpu::rsm::multires::MultiresPass;
use ssgi_gpu::shadow::ShadowPass;
use ssgi_gpu::ssdo::SsdoPass;
use ssgi_gpu::ssilvb::SsilvbPass;

/// Every pass, compiled (a technique's GPU run picks the ones it needs).
pub struct GpuPasses {
    pub ssao: SsaoPass,
    pub hbao: HbaoPass,
    pub gtao: GtaoPass,
    pub vbao: VbaoPass,
    pub ssdo: SsdoPass,
    pub ssilvb: SsilvbPass,
    pub shadow: ShadowPass,
    pub rsm: RsmPass,
    pub multires: MultiresPass,
    pub gbuffer: GBufferPass,
}

impl GpuPasses {
    pub fn new(ctx: &GpuContext) -> Result<GpuPasses> {
        Ok(GpuPasses {
            ssao: SsaoPass::new(ctx)?,
            hbao: HbaoPass::new(ctx)?,
            gtao: GtaoPass::new(ctx)?,
            vbao: VbaoPass::new(ctx)?,
            ssdo: SsdoPass::new(ctx)?,
            ssilvb: SsilvbPass::new(ctx)?,
            shadow: ShadowPass::new(ctx)?,
            rsm: RsmPass::new(ctx)?,
            multires: MultiresPass::new(ctx)?,
            gbuffer: GBufferPass::new(ctx)?,
        })
    }
}
