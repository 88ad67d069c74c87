//! The shared library packaged as `binaries/linux64/Mooring.so`: mooring-fmu-binary's 34 FMI
//! functions (`#[no_mangle]`, exported from this cdylib as from any crate it links), linked by
//! `fmu-build/build-libs.sh` with zig for glibc 2.28 (see this package's Cargo.toml for why it
//! is a package of its own).

use mooring_fmu_binary as _;
