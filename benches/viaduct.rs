//! Benchmark placeholder; filled by the issue that owns this subsystem.
fn main() {}
