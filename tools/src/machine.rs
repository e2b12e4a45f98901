//! Naming the machine a measurement ran on.

use serde::Serialize;
use ssgi_gpu::AdapterDescription;

#[derive(Clone, Debug, Serialize)]
pub struct Machine {
    /// CPU model as the OS reports it.
    pub cpu: String,
    /// Threads rayon runs on.
    pub threads: usize,
    pub os: String,
    /// The GPU adapter the GPU figures come from, if any.
    pub adapter: Option<AdapterDescription>,
}

pub fn describe(adapter: Option<AdapterDescription>) -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    Machine {
        cpu,
        threads: rayon::current_num_threads(),
        os: std::env::consts::OS.to_string(),
        adapter,
    }
}
