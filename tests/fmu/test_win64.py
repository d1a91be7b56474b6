"""The FMUs' win64 binary: what it links against, what it exports, and, under Wine, the same
θ_HT walk and FMU-state round trip as the linux64 binary, bit for bit, through FMI 2.0 and
FMI 3.0.

scripts/test.sh builds what these tests run: the FMU driver (fmu/driver) natively and for
Windows, and tests/fmu/wine/bcryptprimitives.c, a stand-in for the one DLL that Rust's
standard library imports and Wine 8 lacks.
"""
import os
import re
import subprocess
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("CPG_BIPED_FMU", ROOT / "cpg_biped.fmu"))
FMU3 = Path(os.environ.get("CPG_BIPED_FMU3", ROOT / "cpg_biped_fmi3.fmu"))
WIN = ROOT / "target" / "x86_64-pc-windows-gnu" / "release"
DRIVER_LINUX = ROOT / "target" / "release" / "fmu-driver"
DRIVER_WIN = WIN / "fmu-driver.exe"
SHIM = WIN / "bcryptprimitives.dll"
# What Windows itself ships: the C runtime, the kernel, and the API sets of Windows 10.
SYSTEM_DLLS = re.compile(r"^(kernel32|ntdll|msvcrt|ucrtbase|advapi32|bcrypt|bcryptprimitives|userenv|ws2_32|"
                         r"api-ms-win-[a-z0-9-]+)\.dll$", re.IGNORECASE)


def built(path):
    if not path.exists():
        pytest.fail(f"{path} is missing: scripts/test.sh builds it")
    return path


@pytest.fixture(scope="module")
def binaries(tmp_path_factory):
    """The FMU's two binaries, unpacked."""
    out = tmp_path_factory.mktemp("binaries")
    with zipfile.ZipFile(FMU) as z:
        names = set(z.namelist())
        for platform, lib in [("linux64", "cpg_biped.so"), ("win64", "cpg_biped.dll")]:
            assert f"binaries/{platform}/{lib}" in names, f"the FMU has no {platform} binary"
        z.extractall(out, members=["binaries/linux64/cpg_biped.so", "binaries/win64/cpg_biped.dll"])
    return out / "binaries/linux64/cpg_biped.so", out / "binaries/win64/cpg_biped.dll"


def objdump(dll):
    return subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], check=True,
                          capture_output=True, text=True).stdout


def test_the_dll_needs_only_what_windows_ships(binaries):
    needed = re.findall(r"DLL Name: (\S+)", objdump(binaries[1]))
    assert needed, "objdump found no imports"
    foreign = [d for d in needed if not SYSTEM_DLLS.match(d)]
    assert foreign == [], f"the DLL needs {foreign} (libgcc, winpthread or the like)"


def test_the_dll_exports_the_fmi_symbols_of_the_linux_build(binaries):
    so, dll = binaries
    linux = subprocess.run(["nm", "-D", "--defined-only", str(so)], check=True, capture_output=True,
                           text=True).stdout
    windows = objdump(dll)
    for prefix, count in [("fmi2", 44), ("fmi3", 75)]:  # every function of fmi2/fmi3Functions.h
        linux_names = set(re.findall(rf"\b({prefix}\w+)$", linux, re.MULTILINE))
        windows_names = set(re.findall(rf"\]\s+({prefix}\w+)$", windows, re.MULTILINE))
        assert len(linux_names) == count, prefix
        assert windows_names == linux_names, prefix


def drive(tmp_path, *args):
    """The driver's reports for `args`: (natively, under Wine)."""
    linux = subprocess.run([str(built(DRIVER_LINUX)), *args], capture_output=True, text=True, timeout=120)
    assert linux.returncode == 0, linux.stderr
    # The driver and the stand-in side by side: a DLL's imports are looked up in the
    # directory of the program first.
    for f in (built(DRIVER_WIN), built(SHIM)):
        (tmp_path / f.name).write_bytes(f.read_bytes())
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(tmp_path / "wineprefix"), DISPLAY="")
    wine = subprocess.run(["wine", str(tmp_path / DRIVER_WIN.name), *args], capture_output=True, text=True,
                          env=env, timeout=600)
    assert wine.returncode == 0, wine.stdout + wine.stderr
    return linux.stdout, wine.stdout


def test_under_wine_the_win64_binary_walks_and_round_trips_as_the_linux64_one(tmp_path):
    linux, wine = drive(tmp_path, str(FMU))
    assert "fallen false" in linux and "identical true" in linux
    assert float(re.search(r"^x1 (\S+)", linux, re.MULTILINE).group(1)) > 20.0
    # Every Real output after every step, and the state's bytes: the same bits.
    assert wine == linux


def test_under_wine_the_fmi3_entry_points_match_linux_and_fmi2(tmp_path):
    linux, wine = drive(tmp_path, "--fmi3", str(FMU3))
    assert "fallen false" in linux and "identical true" in linux
    assert wine == linux
    # The same walk as through FMI 2.0: every output's final bits.
    fmi2, _ = drive(tmp_path, str(FMU))
    finals = lambda report: dict(re.findall(r"^(\S+) \S+ ([0-9a-f]{16})$", report, re.MULTILINE))
    f2, f3 = finals(fmi2), finals(linux)
    assert f3["x1"] == f2["x1"] and f3["omega[7]"] == f2["omega_8"]
    shared = set(f2) & set(f3)
    assert len(shared) > 30 and all(f2[k] == f3[k] for k in shared)
