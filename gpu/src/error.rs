//! Errors of the GPU crate. The no-adapter error says how to get one.

/// What can go wrong on the GPU side.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found{}. Without a hardware GPU, install Mesa's software Vulkan driver \
         (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers`, which provides lavapipe) or use \
         its GL driver with WGPU_BACKEND=gl (llvmpipe, package libgl1-mesa-dri)",
        .backends.as_ref().map(|b| format!(" for WGPU_BACKEND={b}")).unwrap_or_default()
    )]
    NoAdapter { backends: Option<String> },

    #[error("WGPU_ADAPTER_NAME={wanted} matches no adapter; available: {available}")]
    AdapterNotFound { wanted: String, available: String },

    #[error("adapter {adapter} cannot create a device: {message}")]
    Device { adapter: String, message: String },

    #[error("adapter {adapter} lacks {what}")]
    Unsupported { adapter: String, what: String },

    /// A wgpu validation or out-of-memory error caught by an error scope.
    #[error("{pass}: GPU error: {message}")]
    Validation { pass: String, message: String },

    /// A user's shader does not compile or does not fit the pass interface; `at` is the
    /// (line, column) in the user's own file, when the error has one.
    #[error("{path}{}: {message}", at.map(|(l, c)| format!(":{l}:{c}")).unwrap_or_default())]
    Shader {
        path: String,
        at: Option<(u32, u32)>,
        message: String,
    },

    /// A pass's resources do not match the bindings its shader declares.
    #[error("{pass}: {message}")]
    Binding { pass: String, message: String },

    #[error("reading back {what}: {message}")]
    Readback { what: String, message: String },
}

pub type Result<T> = std::result::Result<T, GpuError>;
