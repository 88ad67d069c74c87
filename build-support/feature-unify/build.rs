// A build script, so that cargo resolves the crate's build-dependencies (their features are
// what it unifies on the host side, for proc-macros and build scripts).
fn main() {}
