/* ProcessPrng, the one export of Windows 10's bcryptprimitives.dll that Rust's standard
 * library imports (for HashMap keys). Wine 8 (Debian 12) has no bcryptprimitives.dll, so
 * the Wine test puts this stand-in beside the driver; on Windows the system's own is used.
 * It fills the buffer from RtlGenRandom (advapi32's SystemFunction036). */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
