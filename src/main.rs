//! The `ssgi` command-line program. Everything lives in the `ssgi-tools` crate (tools/); this
//! shim only lets `cargo run --release -- …` work from the repository root and lets the
//! integration tests in tests/ find the binary.

fn main() -> std::process::ExitCode {
    ssgi_tools::main()
}
