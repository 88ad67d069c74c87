/*
 * Test-only stand-in for Windows' bcryptprimitives.dll, which Wine 8.0 lacks: Rust's std
 * (the harness and the FMU's Mooring.dll) imports ProcessPrng from it. Placed beside the
 * harness executable under wine by tests/wine/run.sh, never shipped in the FMU (Windows 10
 * and later have the real one).
 *
 * ProcessPrng (BOOL ProcessPrng(PBYTE, SIZE_T), always TRUE on Windows) is implemented with
 * advapi32's SystemFunction036 (RtlGenRandom), in chunks of at most ULONG_MAX bytes.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0xffffffffu ? 0xffffffffu : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
