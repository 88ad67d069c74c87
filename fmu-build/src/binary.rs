//! What a `--library` file must be before it is packaged: a shared library of the platform
//! named, exporting the FMI 2.0 functions.
//!
//! * `linux64`: an ELF file of class 64, little-endian, version 1, type `ET_DYN` (a shared
//!   object), machine `EM_X86_64`; its exports the defined global or weak functions of the
//!   dynamic symbol table (the section of type `SHT_DYNSYM` and its string table, through the
//!   section headers; a stripped library keeps both);
//! * `win64`: a PE image (`MZ`, the `PE\0\0` signature at `e_lfanew`), machine `0x8664`
//!   (x86-64), the `IMAGE_FILE_DLL` characteristic, an optional header of magic `0x20b`
//!   (PE32+); its exports the names of the export directory's name table;
//! * every file: each section's bytes inside the file (a truncated library is refused), and
//!   every one of the 34 FMI 2.0 functions ([`fmi2_slave::Function::ALL`], the names the
//!   library's `export_fmi2!` expands) among its exports.
//!
//! The other platforms of FMI 2.0 (`linux32`, `win32`, `darwin32`, `darwin64`) are refused:
//! no library is built for them and none could be checked. The headers are parsed here (a few
//! fixed offsets of each format) rather than with a crate: the checks are these few fields,
//! and each refusal says which field holds what.

use fmi2_slave::Function;

/// Why a file is not the library a platform needs.
pub type Refusal = String;

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(
        b.get(at..at.checked_add(2)?)?.try_into().ok()?,
    ))
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        b.get(at..at.checked_add(4)?)?.try_into().ok()?,
    ))
}

fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        b.get(at..at.checked_add(8)?)?.try_into().ok()?,
    ))
}

/// The NUL-terminated string at `at` (at most 4096 bytes).
fn c_str(b: &[u8], at: usize) -> Option<&str> {
    let rest = b.get(at..)?;
    let rest = &rest[..rest.len().min(4096)];
    let end = rest.iter().position(|&c| c == 0)?;
    std::str::from_utf8(&rest[..end]).ok()
}

/// `[at, at + len)` as a range inside a file of `size` bytes.
fn inside(at: u64, len: u64, size: usize) -> bool {
    at.checked_add(len).is_some_and(|end| end <= size as u64)
}

/// A short description of a file's first bytes, for a refusal.
fn kind_of(b: &[u8]) -> String {
    if b.starts_with(b"\x7fELF") {
        "an ELF file".into()
    } else if b.starts_with(b"MZ") {
        "a DOS/PE file".into()
    } else if b.is_empty() {
        "empty".into()
    } else {
        let head: String = b
            .iter()
            .take(8)
            .map(|c| format!("{c:02x}"))
            .collect::<Vec<_>>()
            .join(" ");
        format!("neither ELF nor PE (it starts with {head})")
    }
}

const ET_DYN: u16 = 3;
const EM_X86_64: u16 = 62;
const SHT_STRTAB: u32 = 3;
const SHT_NOBITS: u32 = 8;
const SHT_DYNSYM: u32 = 11;
const STT_FUNC: u8 = 2;

/// The exported function names of an ELF64 x86-64 shared object (module docs).
fn elf_exports(b: &[u8]) -> Result<Vec<String>, Refusal> {
    if !b.starts_with(b"\x7fELF") {
        return Err(format!("not an ELF shared object: {}", kind_of(b)));
    }
    if b.len() < 64 {
        return Err(format!(
            "a truncated ELF file ({} bytes, shorter than its 64-byte header)",
            b.len()
        ));
    }
    let (class, data, version) = (b[4], b[5], b[6]);
    if class != 2 {
        return Err(format!(
            "an ELF file of class {class} (EI_CLASS; 64-bit is 2): not a 64-bit library"
        ));
    }
    if data != 1 || version != 1 {
        return Err(format!(
            "an ELF file with EI_DATA {data} and EI_VERSION {version} (little-endian version 1 \
             expected)"
        ));
    }
    let e_type = u16_at(b, 16).unwrap_or(0);
    if e_type != ET_DYN {
        let what = match e_type {
            1 => "a relocatable object (ET_REL)",
            2 => "an executable (ET_EXEC)",
            4 => "a core dump (ET_CORE)",
            _ => "of an unknown type",
        };
        return Err(format!(
            "an ELF file {what}, e_type {e_type}: not a shared object (ET_DYN, 3)"
        ));
    }
    let machine = u16_at(b, 18).unwrap_or(0);
    if machine != EM_X86_64 {
        return Err(format!(
            "an ELF shared object for machine {machine:#x} (e_machine), not x86-64 ({EM_X86_64:#x})"
        ));
    }
    let truncated = |what: &str| {
        format!(
            "a truncated or damaged ELF file ({} bytes): {what} lies beyond its end",
            b.len()
        )
    };
    let shoff = u64_at(b, 0x28).unwrap_or(0);
    let shentsize = u16_at(b, 0x3A).unwrap_or(0);
    let shnum = u16_at(b, 0x3C).unwrap_or(0);
    if shoff == 0 || shnum == 0 {
        return Err(
            "an ELF shared object without section headers (its dynamic symbol table \
                    cannot be found)"
                .into(),
        );
    }
    if shentsize != 64 {
        return Err(format!(
            "an ELF file with section headers of {shentsize} bytes (64 expected)"
        ));
    }
    if !inside(shoff, u64::from(shnum) * 64, b.len()) {
        return Err(truncated("the section header table"));
    }
    struct Section {
        kind: u32,
        offset: u64,
        size: u64,
        link: u32,
        entsize: u64,
    }
    let sections: Vec<Section> = (0..usize::from(shnum))
        .map(|i| {
            let at = shoff as usize + 64 * i;
            Section {
                kind: u32_at(b, at + 4).unwrap_or(0),
                offset: u64_at(b, at + 24).unwrap_or(0),
                size: u64_at(b, at + 32).unwrap_or(0),
                link: u32_at(b, at + 40).unwrap_or(0),
                entsize: u64_at(b, at + 56).unwrap_or(0),
            }
        })
        .collect();
    for (i, s) in sections.iter().enumerate() {
        if s.kind != SHT_NOBITS && s.kind != 0 && !inside(s.offset, s.size, b.len()) {
            return Err(truncated(&format!("section {i}")));
        }
    }
    let Some(dynsym) = sections.iter().find(|s| s.kind == SHT_DYNSYM) else {
        return Err(
            "an ELF shared object without a dynamic symbol table (.dynsym): it exports \
                    nothing"
                .into(),
        );
    };
    let strtab = sections
        .get(dynsym.link as usize)
        .filter(|s| s.kind == SHT_STRTAB)
        .ok_or("the dynamic symbol table's string table (sh_link) is not a string table")?;
    if dynsym.entsize != 24 {
        return Err(format!(
            "dynamic symbols of {} bytes (24 expected)",
            dynsym.entsize
        ));
    }
    let strings = &b[strtab.offset as usize..(strtab.offset + strtab.size) as usize];
    let mut names = Vec::new();
    for k in 0..(dynsym.size / 24) as usize {
        let at = dynsym.offset as usize + 24 * k;
        let (name, info, other, shndx) = (
            u32_at(b, at).unwrap_or(0),
            b[at + 4],
            b[at + 5],
            u16_at(b, at + 6).unwrap_or(0),
        );
        let (bind, kind, visibility) = (info >> 4, info & 0xf, other & 3);
        // Defined (not SHN_UNDEF), global or weak, a function, default or protected visibility.
        let exported =
            shndx != 0 && matches!(bind, 1 | 2) && kind == STT_FUNC && matches!(visibility, 0 | 3);
        if exported {
            if let Some(n) = c_str(strings, name as usize) {
                names.push(n.to_string());
            }
        }
    }
    Ok(names)
}

const IMAGE_FILE_MACHINE_AMD64: u16 = 0x8664;
const IMAGE_FILE_DLL: u16 = 0x2000;
const PE32_PLUS: u16 = 0x20b;

/// The export names of a PE32+ x86-64 DLL (module docs).
fn pe_exports(b: &[u8]) -> Result<Vec<String>, Refusal> {
    if !b.starts_with(b"MZ") {
        return Err(format!("not a Windows DLL: {}", kind_of(b)));
    }
    let truncated = |what: &str| {
        format!(
            "a truncated or damaged PE file ({} bytes): {what} lies beyond its end",
            b.len()
        )
    };
    let pe = u32_at(b, 0x3C).ok_or_else(|| truncated("the DOS header"))? as usize;
    if b.get(pe..pe.saturating_add(4)) != Some(b"PE\0\0".as_slice()) {
        return Err(format!(
            "an MZ file without the PE signature at e_lfanew ({pe:#x}): not a Windows DLL"
        ));
    }
    let coff = pe + 4;
    let machine = u16_at(b, coff).ok_or_else(|| truncated("the COFF header"))?;
    let sections = usize::from(u16_at(b, coff + 2).ok_or_else(|| truncated("the COFF header"))?);
    let optional_size =
        usize::from(u16_at(b, coff + 16).ok_or_else(|| truncated("the COFF header"))?);
    let characteristics = u16_at(b, coff + 18).ok_or_else(|| truncated("the COFF header"))?;
    if machine != IMAGE_FILE_MACHINE_AMD64 {
        return Err(format!(
            "a PE image for machine {machine:#06x}, not x86-64 ({IMAGE_FILE_MACHINE_AMD64:#06x})"
        ));
    }
    if characteristics & IMAGE_FILE_DLL == 0 {
        return Err(format!(
            "a PE image that is not a DLL (characteristics {characteristics:#06x} without \
             IMAGE_FILE_DLL, {IMAGE_FILE_DLL:#06x})"
        ));
    }
    let opt = coff + 20;
    let magic = u16_at(b, opt).ok_or_else(|| truncated("the optional header"))?;
    if magic != PE32_PLUS {
        return Err(format!(
            "a PE image with optional header magic {magic:#x}, not PE32+ ({PE32_PLUS:#x}): not a \
             64-bit DLL"
        ));
    }
    // PE32+: NumberOfRvaAndSizes at 108, the data directories from 112, the export table first.
    let dirs = u32_at(b, opt + 108).ok_or_else(|| truncated("the optional header"))?;
    if optional_size < 120 || dirs == 0 {
        return Err("a DLL without an export directory: it exports nothing".into());
    }
    let export_rva = u32_at(b, opt + 112).ok_or_else(|| truncated("the optional header"))?;
    let table = opt + optional_size;
    struct Section {
        va: u32,
        virtual_size: u32,
        raw_size: u32,
        raw: u32,
    }
    let mut list = Vec::with_capacity(sections);
    for i in 0..sections {
        let at = table + 40 * i;
        let s = Section {
            virtual_size: u32_at(b, at + 8).ok_or_else(|| truncated("the section table"))?,
            va: u32_at(b, at + 12).ok_or_else(|| truncated("the section table"))?,
            raw_size: u32_at(b, at + 16).ok_or_else(|| truncated("the section table"))?,
            raw: u32_at(b, at + 20).ok_or_else(|| truncated("the section table"))?,
        };
        if !inside(u64::from(s.raw), u64::from(s.raw_size), b.len()) {
            return Err(truncated(&format!("section {i}")));
        }
        list.push(s);
    }
    // The file offset of a relative virtual address.
    let offset = |rva: u32| -> Option<usize> {
        let s = list.iter().find(|s| {
            rva >= s.va
                && u64::from(rva) < u64::from(s.va) + u64::from(s.virtual_size.max(s.raw_size))
        })?;
        let within = rva - s.va;
        (within < s.raw_size).then(|| (s.raw + within) as usize)
    };
    if export_rva == 0 {
        return Err("a DLL without an export directory: it exports nothing".into());
    }
    let dir = offset(export_rva).ok_or("the export directory is outside every section")?;
    let count = u32_at(b, dir + 24).ok_or_else(|| truncated("the export directory"))?;
    let names_rva = u32_at(b, dir + 32).ok_or_else(|| truncated("the export directory"))?;
    if count > 1_000_000 {
        return Err(format!("an export directory of {count} names"));
    }
    let mut names = Vec::with_capacity(count as usize);
    if count > 0 {
        let array = offset(names_rva).ok_or("the export name table is outside every section")?;
        for k in 0..count as usize {
            let rva = u32_at(b, array + 4 * k).ok_or_else(|| truncated("the export name table"))?;
            let at = offset(rva).ok_or("an export name is outside every section")?;
            names.push(
                c_str(b, at)
                    .ok_or("an export name is not a terminated string")?
                    .to_string(),
            );
        }
    }
    Ok(names)
}

/// The platforms whose libraries are checked (and so packaged).
pub const CHECKED: [&str; 2] = ["linux64", "win64"];

/// Check that `bytes` are the FMU library of `platform` (module docs): `Ok` with the number of
/// functions it exports, else why not.
pub fn check(platform: &str, bytes: &[u8]) -> Result<usize, Refusal> {
    let exports = match platform {
        "linux64" => elf_exports(bytes)?,
        "win64" => pe_exports(bytes)?,
        other => {
            return Err(format!(
                "the libraries of {other} are not checked (fmu-build packages those of {} only)",
                CHECKED.join(" and ")
            ))
        }
    };
    let missing: Vec<&str> = Function::ALL
        .iter()
        .map(|f| f.name())
        .filter(|n| !exports.iter().any(|e| e == n))
        .collect();
    if !missing.is_empty() {
        let shown = missing
            .iter()
            .take(5)
            .copied()
            .collect::<Vec<_>>()
            .join(", ");
        return Err(format!(
            "it exports {} of the {} FMI 2.0 functions: missing {shown}{}",
            Function::ALL.len() - missing.len(),
            Function::ALL.len(),
            if missing.len() > 5 { ", ..." } else { "" }
        ));
    }
    Ok(exports.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn not_libraries_refused() {
        for (platform, bytes, says) in [
            ("linux64", &b""[..], "empty"),
            (
                "linux64",
                b"my-host\n",
                "neither ELF nor PE (it starts with 6d 79",
            ),
            (
                "linux64",
                b"MZ\x90\x00",
                "not an ELF shared object: a DOS/PE file",
            ),
            (
                "win64",
                b"\x7fELF\x02\x01\x01",
                "not a Windows DLL: an ELF file",
            ),
            (
                "linux64",
                b"\x7fELF\x02\x01\x01",
                "truncated ELF file (7 bytes",
            ),
            ("win64", b"MZ", "truncated or damaged PE file (2 bytes)"),
            ("darwin64", b"\xcf\xfa\xed\xfe", "not checked"),
        ] {
            let e = check(platform, bytes).unwrap_err();
            assert!(e.contains(says), "{platform} {bytes:?}: {e}");
        }
    }

    /// An ELF header of class `class`, type `e_type`, machine `machine`, no sections.
    fn elf_header(class: u8, e_type: u16, machine: u16) -> Vec<u8> {
        let mut h = vec![0u8; 64];
        h[..4].copy_from_slice(b"\x7fELF");
        h[4] = class;
        h[5] = 1;
        h[6] = 1;
        h[16..18].copy_from_slice(&e_type.to_le_bytes());
        h[18..20].copy_from_slice(&machine.to_le_bytes());
        h
    }

    #[test]
    fn elf_fields_checked() {
        for (h, says) in [
            (elf_header(1, 3, 62), "class 1"),
            (elf_header(2, 2, 62), "an executable (ET_EXEC), e_type 2"),
            (elf_header(2, 1, 62), "relocatable"),
            (elf_header(2, 3, 183), "machine 0xb7"),
            (elf_header(2, 3, 62), "without section headers"),
        ] {
            let e = check("linux64", &h).unwrap_err();
            assert!(e.contains(says), "{says}: {e}");
        }
    }
}
